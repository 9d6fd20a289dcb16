// Internal to render/: SVG to PNG through librsvg and cairo (Debian's
// librsvg2), at the SVG's own size in px, on white.
#pragma once

#include <string>

#include "absl/status/statusor.h"

namespace palletplan::render {

// PNG bytes of `svg`. INTERNAL naming librsvg's or cairo's error when the
// SVG cannot be read or drawn; INVALID_ARGUMENT when it is larger than
// cairo's 32767 x 32767 px.
absl::StatusOr<std::string> SvgToPng(const std::string& svg);

}  // namespace palletplan::render
