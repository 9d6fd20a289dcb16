// Rules of the server that BuildOrder does not enforce (string lengths,
// plan size), shared by the handlers.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "palletplan/v1/pallet.pb.h"
#include "server/server_options.h"

namespace palletplan {

inline constexpr size_t kMaxIdLength = 256;  // order_id, sku

// order_id and every sku at most kMaxIdLength bytes. `prefix` goes before
// field paths ("order." in VerifyPlan).
absl::Status CheckOrderStrings(const v1::PlanPalletRequest& order, absl::string_view prefix);

// Prefixes the message of a non-OK status with `prefix` (e.g. "order.").
absl::Status WithFieldPrefix(const absl::Status& status, absl::string_view prefix);

}  // namespace palletplan
