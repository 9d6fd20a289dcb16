#include "server/services.h"

#include "server/pallet_service.h"

namespace palletplan {

absl::Status RegisterServices(const ServiceEnv* env, ServiceRegistry* registry) {
  // palletplan.v1.PalletService: PlanPallet, VerifyPlan.
  registry->Add(std::make_unique<PalletService>(env), "palletplan.v1.PalletService");

  // Other services of palletplan.v1 go here, one block each.

  return absl::OkStatus();
}

}  // namespace palletplan
