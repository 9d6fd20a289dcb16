// palletplan.v1.PalletService on gRPC's synchronous API: each method hands
// its call to one handler (plan_pallet_handler.h, verify_plan_handler.h) and
// logs one line. The handlers run the work on the worker pool.
//
// Thread safety: methods are called concurrently by gRPC; the service holds
// only the immutable environment.
#pragma once

#include "palletplan/v1/pallet.grpc.pb.h"
#include "server/service_env.h"

namespace palletplan {

class PalletService final : public v1::PalletService::Service {
 public:
  // REQUIRES: `env` outlives the service.
  explicit PalletService(const ServiceEnv* env) : env_(env) {}
  PalletService(const PalletService&) = delete;
  PalletService& operator=(const PalletService&) = delete;

  grpc::Status PlanPallet(grpc::ServerContext* context, const v1::PlanPalletRequest* request,
                          v1::PlanPalletResponse* response) override;
  grpc::Status VerifyPlan(grpc::ServerContext* context, const v1::VerifyPlanRequest* request,
                          v1::VerifyPlanResponse* response) override;

 private:
  const ServiceEnv* env_;
};

}  // namespace palletplan
