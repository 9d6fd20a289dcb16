#include "server/unary_call.h"

#include <algorithm>
#include <chrono>

#include "absl/strings/str_cat.h"

namespace palletplan {

UnaryCall::UnaryCall(const Spec& spec, grpc::CallbackServerContext* context)
    : spec_(spec),
      deadline_(SteadyDeadline(*context)),
      peer_(context->peer()),
      source_(deadline_ ? StopSource(*deadline_) : StopSource()),
      start_(Clock::now()) {}

grpc::ServerUnaryReactor* UnaryCall::Start(const Spec& spec, const ServiceEnv& env,
                                           grpc::CallbackServerContext* context,
                                           const grpc::ByteBuffer* request, Body body) {
  auto* call = new UnaryCall(spec, context);
  call->body_ = std::move(body);
  absl::StatusOr<Caller> caller = env.auth->Authenticate(*context);
  if (!caller.ok()) {
    call->End(caller.status());
    return call;
  }
  call->caller_ = *std::move(caller);
  if (call->caller_.authenticated) call->log_.caller = call->caller_.client_id;
  grpc::ByteBuffer bytes(*request);  // shares the slices
  if (!call->body_.parse(&bytes)) {
    call->End(absl::InvalidArgumentError(absl::StrCat(
        "request: not a valid ", call->body_.request_type,
        " (the protobuf bytes do not parse; ", request->Length(), " bytes)")));
    return call;
  }
  absl::StatusOr<Work> work = call->body_.prepare(*call, &call->log_);
  if (!work.ok()) {
    call->End(work.status());
    return call;
  }
  WorkerPool::Task task;
  task.run = [call, work = *std::move(work)] { call->Run(work); };
  task.reject = [call](absl::Status status) { call->End(std::move(status)); };
  task.give_up = Clock::now() + std::chrono::milliseconds(env.options.queue_wait_ms);
  task.deadline = call->deadline_;
  // Fair between clients: by the credential's name, or by connection when
  // nobody is authenticated.
  const std::string& client =
      call->caller_.authenticated ? call->caller_.client_id : call->peer_;
  if (absl::Status queued = spec.pool->Submit(client, std::move(task)); !queued.ok()) {
    call->End(std::move(queued));
  }
  return call;
}

void UnaryCall::Run(const Work& work) {
  absl::Status status = source_.stop_requested() ? absl::CancelledError("call cancelled while queued")
                                                  : work();
  // gRPC's deadline timer (millisecond timestamps) may cancel the call a
  // little before the deadline as read here: a stop that near it is the
  // deadline's.
  if (deadline_ && Clock::now() + std::chrono::milliseconds(10) >= *deadline_) {
    status = absl::DeadlineExceededError(
        absl::StrCat("deadline exceeded, ", spec_.stopped_what, " stopped"));
  } else if (source_.stop_requested()) {
    status = absl::CancelledError(absl::StrCat("call cancelled, ", spec_.stopped_what, " stopped"));
  }
  End(std::move(status));
}

void UnaryCall::End(absl::Status status) {
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  LogRequest(spec_.rpc, log_, static_cast<int>(status.code()), std::string(status.message()), ms,
             peer_);
  if (status.ok()) body_.respond();
  Finish(ToGrpcStatus(status));  // `this` may be deleted from here on (OnDone)
}

}  // namespace palletplan
