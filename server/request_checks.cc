#include "server/request_checks.h"

#include "absl/strings/str_cat.h"

namespace palletplan {

absl::Status CheckOrderRequest(const v1::PlanPalletRequest& order, absl::string_view prefix) {
  if (!order.has_pallet()) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "pallet: required"));
  }
  if (order.order_id().size() > kMaxIdLength) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "order_id: at most ", kMaxIdLength,
                                                   " bytes, got ", order.order_id().size()));
  }
  for (int i = 0; i < order.items_size(); ++i) {
    if (order.items(i).sku().size() > kMaxIdLength) {
      return absl::InvalidArgumentError(absl::StrCat(prefix, "items[", i, "].sku: at most ",
                                                     kMaxIdLength, " bytes, got ",
                                                     order.items(i).sku().size()));
    }
  }
  return absl::OkStatus();
}

absl::Status WithFieldPrefix(const absl::Status& status, absl::string_view prefix) {
  if (status.ok() || prefix.empty()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, status.message()));
}

}  // namespace palletplan
