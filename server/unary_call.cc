#include "server/unary_call.h"

#include <algorithm>

namespace palletplan {

UnaryCall::UnaryCall(const char* rpc, grpc::CallbackServerContext* context)
    : rpc_(rpc),
      deadline_(SteadyDeadline(*context)),
      peer_(context->peer()),
      source_(deadline_ ? StopSource(*deadline_) : StopSource()),
      start_(Clock::now()) {}

grpc::ServerUnaryReactor* UnaryCall::Start(const char* rpc, const ServiceEnv& env,
                                           grpc::CallbackServerContext* context,
                                           const Prepare& prepare, std::function<void()> clear) {
  auto* call = new UnaryCall(rpc, context);
  call->clear_ = std::move(clear);
  absl::StatusOr<Work> work = prepare(*call, &call->log_);
  if (!work.ok()) {
    call->End(work.status());
    return call;
  }
  // Do not wait for a slot past the call's deadline.
  std::chrono::milliseconds wait(env.options.queue_wait_ms);
  if (call->deadline_) {
    wait = std::clamp(
        std::chrono::duration_cast<std::chrono::milliseconds>(*call->deadline_ - Clock::now()),
        std::chrono::milliseconds(0), wait);
  }
  absl::StatusOr<std::future<void>> admitted =
      env.pool->Submit([call, work = *std::move(work)] { call->Run(work); }, wait);
  if (!admitted.ok()) call->End(admitted.status());
  return call;
}

void UnaryCall::Run(const Work& work) {
  absl::Status status = work();
  if (deadline_ && Clock::now() >= *deadline_) {
    status = absl::DeadlineExceededError("deadline exceeded, planning stopped");
  } else if (source_.stop_requested()) {
    status = absl::CancelledError("call cancelled, planning stopped");
  }
  End(std::move(status));
}

void UnaryCall::End(absl::Status status) {
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  LogRequest(rpc_, log_, static_cast<int>(status.code()), std::string(status.message()), ms,
             peer_);
  if (!status.ok()) clear_();
  Finish(ToGrpcStatus(status));  // `this` may be deleted from here on (OnDone)
}

}  // namespace palletplan
