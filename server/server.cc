#include "server/server.h"

#include <algorithm>
#include <thread>

#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"
#include "planner/status.h"
#include "api/address.h"
#include "spdlog/spdlog.h"

namespace palletplan {

ServerOptions SanitizeServerOptions(ServerOptions o) {
  if (o.workers <= 0) o.workers = 2;
  o.workers = std::min(o.workers, 256);
  if (o.max_concurrent_plans <= 0) o.max_concurrent_plans = o.workers;
  o.max_concurrent_plans = std::max(o.max_concurrent_plans, o.workers);
  o.queue_wait_ms = std::clamp(o.queue_wait_ms, 0, 600000);
  if (o.plan_threads <= 0) {
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    o.plan_threads = std::max(1, hw / o.workers);
  }
  o.max_boxes = std::max<int64_t>(1, o.max_boxes);
  o.max_case_types = std::max<int64_t>(1, o.max_case_types);
  o.max_message_bytes = std::max(1024, o.max_message_bytes);
  o.grace_period = std::max(std::chrono::milliseconds(0), o.grace_period);
  o.pipeline_defaults.beam.threads = o.plan_threads;
  return o;
}

absl::StatusOr<std::unique_ptr<PalletServer>> PalletServer::Start(const ServerOptions& options) {
  if (const std::string problem = AddressProblem(options.listen, 0, /*allow_scheme=*/false);
      !problem.empty()) {
    return absl::InvalidArgumentError("listen: " + problem);
  }
  std::unique_ptr<PalletServer> s(new PalletServer());
  s->env_.options = SanitizeServerOptions(options);
  const ServerOptions& o = s->env_.options;
  s->pool_ = std::make_unique<WorkerPool>(o.workers, o.max_concurrent_plans);
  s->env_.pool = s->pool_.get();
  RETURN_IF_ERROR(RegisterServices(&s->env_, &s->registry_));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(o.listen, grpc::InsecureServerCredentials(), &s->port_);
  // gRPC sets SO_REUSEPORT by default: a second palletd on a port in use
  // would start and take half of the calls. Without it, it cannot listen.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(o.max_message_bytes);
  builder.SetMaxSendMessageSize(std::max(o.max_message_bytes, 64 << 20));
  for (const auto& service : s->registry_.services()) builder.RegisterService(service.get());
  s->server_ = builder.BuildAndStart();
  if (!s->server_ || s->port_ == 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", o.listen, " (address in use, or not this host's?)"));
  }
  const size_t colon = o.listen.rfind(':');
  s->address_ = absl::StrCat(o.listen.substr(0, colon), ":", s->port_);

  grpc::HealthCheckServiceInterface* health = s->server_->GetHealthCheckService();
  health->SetServingStatus("", true);
  for (const std::string& name : s->registry_.health_names()) {
    health->SetServingStatus(name, true);
  }
  spdlog::info("palletd serving on {} (workers={} max_concurrent_plans={} plan_threads={} "
               "max_boxes={} max_message_bytes={})",
               s->address_, o.workers, o.max_concurrent_plans, o.plan_threads, o.max_boxes,
               o.max_message_bytes);
  return s;
}

void PalletServer::Shutdown(std::chrono::milliseconds grace) {
  std::call_once(shutdown_once_, [&] {
    spdlog::info("palletd shutting down (grace {} ms, {} plans in flight)", grace.count(),
                 pool_->admitted());
    server_->GetHealthCheckService()->SetServingStatus(false);
    pool_->Close();
    server_->Shutdown(std::chrono::system_clock::now() + grace);
    server_->Wait();
    // A call finishes from its worker (unary_call.h): the task ends just
    // after the call does.
    pool_->WaitIdle();
    registry_.RunShutdownHooks();
    spdlog::info("palletd stopped");
  });
}

PalletServer::~PalletServer() {
  if (server_) Shutdown(std::chrono::milliseconds(0));
}

}  // namespace palletplan
