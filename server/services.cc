#include "server/services.h"

#include "palletplan/v1/pallet.grpc.pb.h"
#include "palletplan/v1/sequence.grpc.pb.h"
#include "palletplan/v1/truss.grpc.pb.h"
#include "planner/status.h"
#include "server/handlers.h"
#include "server/register_job_service.h"
#include "server/unary_call.h"

namespace palletplan {
namespace {

// A service of gRPC's callback API over the immutable environment: its
// methods are one line each, Serve(...) of their handler (handlers.h).
template <typename Base>
class EnvService : public Base {
 public:
  // REQUIRES: `env` outlives the service.
  explicit EnvService(const ServiceEnv* env) : env_(env) {}
  EnvService(const EnvService&) = delete;
  EnvService& operator=(const EnvService&) = delete;

 protected:
  const ServiceEnv& env() const { return *env_; }

 private:
  const ServiceEnv* env_;
};

// One raw callback method: Serve(...) of the handler named Handle<Method>,
// on the plan pool; `what` is the work a deadline stops ("planning").
#define PALLETPLAN_UNARY_METHOD(Method, Request, Response, what)                            \
  grpc::ServerUnaryReactor* Method(grpc::CallbackServerContext* context,                   \
                                   const grpc::ByteBuffer* request,                        \
                                   grpc::ByteBuffer* response) override {                  \
    return Serve<Request, Response>({#Method, what, env().pool}, env(), context, request,   \
                                    response, Handle##Method);                             \
  }

using PalletBase = v1::PalletService::WithRawCallbackMethod_PlanPallet<
    v1::PalletService::WithRawCallbackMethod_PlanOrder<
        v1::PalletService::WithRawCallbackMethod_VerifyPlan<v1::PalletService::Service>>>;
class PalletService final : public EnvService<PalletBase> {
 public:
  using EnvService::EnvService;
  PALLETPLAN_UNARY_METHOD(PlanPallet, v1::PlanPalletRequest, v1::PlanPalletResponse, "planning")
  PALLETPLAN_UNARY_METHOD(PlanOrder, v1::PlanOrderRequest, v1::PlanOrderResponse, "planning")
  PALLETPLAN_UNARY_METHOD(VerifyPlan, v1::VerifyPlanRequest, v1::VerifyPlanResponse, "replay")
};

using SequenceBase =
    v1::SequenceService::WithRawCallbackMethod_SequencePlan<v1::SequenceService::Service>;
class SequenceService final : public EnvService<SequenceBase> {
 public:
  using EnvService::EnvService;
  PALLETPLAN_UNARY_METHOD(SequencePlan, v1::SequencePlanRequest, v1::SequencePlanResponse,
                          "sequencing")
};

using TrussBase = v1::TrussService::WithRawCallbackMethod_PlanTruss<v1::TrussService::Service>;
class TrussService final : public EnvService<TrussBase> {
 public:
  using EnvService::EnvService;
  PALLETPLAN_UNARY_METHOD(PlanTruss, v1::PlanTrussRequest, v1::PlanTrussResponse,
                          "truss planning")
};

#undef PALLETPLAN_UNARY_METHOD

}  // namespace

absl::Status RegisterServices(const ServiceEnv* env, ServiceRegistry* registry) {
  // palletplan.v1.PalletService: PlanPallet, PlanOrder, VerifyPlan.
  registry->Add(std::make_unique<PalletService>(env), "palletplan.v1.PalletService");

  // palletplan.v1.JobService: durable jobs (SQLite store, job workers).
  RETURN_IF_ERROR(jobs::RegisterJobService(env, env->options.jobs, registry));

  // palletplan.v1.TrussService: PlanTruss (truss bin placer + bin replay).
  registry->Add(std::make_unique<TrussService>(env), "palletplan.v1.TrussService");

  // palletplan.v1.SequenceService: SequencePlan (robot loading sequence of a
  // plan from anywhere, Pienkosz).
  registry->Add(std::make_unique<SequenceService>(env), "palletplan.v1.SequenceService");

  // Other services of palletplan.v1 go here: a class above and one block.

  return absl::OkStatus();
}

}  // namespace palletplan
