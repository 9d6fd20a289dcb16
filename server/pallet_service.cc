#include "server/pallet_service.h"

#include <chrono>

#include "server/call_context.h"
#include "server/plan_pallet_handler.h"
#include "server/verify_plan_handler.h"

namespace palletplan {
namespace {

// Runs `handler` and logs the request line with its status and time.
template <typename Handler, typename Request, typename Response>
grpc::Status Serve(const char* rpc, const ServiceEnv& env, grpc::ServerContext* context,
                   const Request& request, Response* response, Handler handler) {
  const auto start = std::chrono::steady_clock::now();
  GrpcCallContext call(context);
  RequestLog log;
  const absl::Status status = handler(env, call, request, response, &log);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
          .count();
  LogRequest(rpc, log, static_cast<int>(status.code()), std::string(status.message()), ms,
             call.peer());
  if (!status.ok()) response->Clear();
  return ToGrpcStatus(status);
}

}  // namespace

grpc::Status PalletService::PlanPallet(grpc::ServerContext* context,
                                       const v1::PlanPalletRequest* request,
                                       v1::PlanPalletResponse* response) {
  return Serve("PlanPallet", *env_, context, *request, response, HandlePlanPallet);
}

grpc::Status PalletService::VerifyPlan(grpc::ServerContext* context,
                                       const v1::VerifyPlanRequest* request,
                                       v1::VerifyPlanResponse* response) {
  return Serve("VerifyPlan", *env_, context, *request, response, HandleVerifyPlan);
}

}  // namespace palletplan
