#include "server/call_context.h"

#include <string>

namespace palletplan {

GrpcCallContext::GrpcCallContext(grpc::ServerContext* context) : context_(context) {
  const auto system_deadline = context->deadline();
  const auto system_now = std::chrono::system_clock::now();
  // gRPC reports "no deadline" as a time far in the future.
  if (system_deadline < system_now + std::chrono::hours(24 * 365)) {
    deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   system_deadline - system_now);
  }
}

bool GrpcCallContext::IsCancelled() const { return context_->IsCancelled(); }

std::string GrpcCallContext::peer() const { return context_->peer(); }

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace palletplan
