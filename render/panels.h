// Internal to render/: the SVG documents of render.h, panel by panel.
#pragma once

#include <string>
#include <vector>

#include "render/render.h"
#include "render/scene.h"

namespace palletplan::render {

// One SVG document, one panel per pallet, stacked top to bottom.
std::string PalletsSvg(const std::vector<PalletScene>& pallets, const RenderOptions& options);
// One SVG document, one panel per bin.
std::string TrussSvg(const TrussScene& truss, const RenderOptions& options);

// The text of a box's details: "seq 12, sku A, 8.50 kg, support 83 % on 2
// boxes, approach FRONT_RIGHT[, moved 34.2 mm]" (approach only when the
// scene has a robot model). Shared by the SVG tooltips and the 3D page.
std::string DescribeBox(const PalletScene& scene, int index, const std::string& support);

// Thickness the deck is drawn with (the plan has none): an eighth of the
// deck's longer side, at most 100 mm.
inline int64_t DeckMm(const Pallet& p) {
  const int64_t side = p.length_mm > p.width_mm ? p.length_mm : p.width_mm;
  return side / 8 < 1 ? 1 : side / 8 > 100 ? 100 : side / 8;
}

// The font list of every text element.
inline constexpr char kFontFamily[] = "DejaVu Sans, Verdana, Arial, sans-serif";

}  // namespace palletplan::render
