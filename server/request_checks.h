// Rules of the server that BuildOrder does not enforce (string lengths,
// plan size, a pallet given), shared by the handlers and the jobs.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "palletplan/v1/pallet.pb.h"
#include "server/server_options.h"

namespace palletplan {

inline constexpr size_t kMaxIdLength = 256;  // order_id, sku

// What BuildOrder cannot see in a raw order: the pallet is given (absent it
// would read as sides of 0), order_id and every sku at most kMaxIdLength
// bytes. `prefix` goes before field paths ("order." in VerifyPlan).
absl::Status CheckOrderRequest(const v1::PlanPalletRequest& order, absl::string_view prefix);

// Prefixes the message of a non-OK status with `prefix` (e.g. "order.").
absl::Status WithFieldPrefix(const absl::Status& status, absl::string_view prefix);

}  // namespace palletplan
