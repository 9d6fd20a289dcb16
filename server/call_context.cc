#include "server/call_context.h"

namespace palletplan {

std::optional<CallContext::Clock::time_point> SteadyDeadline(
    const grpc::ServerContextBase& context) {
  const auto system_deadline = context.deadline();
  const auto system_now = std::chrono::system_clock::now();
  if (system_deadline >= system_now + std::chrono::hours(24 * 365)) return std::nullopt;
  return CallContext::Clock::now() +
         std::chrono::duration_cast<CallContext::Clock::duration>(system_deadline - system_now);
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace palletplan
