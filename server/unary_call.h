// One unary RPC on gRPC's callback API. On the gRPC thread the handler reads
// and checks the request (cheap) and returns the call's work; the work runs
// on the worker pool, never on a gRPC thread, and the call finishes from the
// worker. The gRPC thread waits at most queue_wait_ms for a pool slot (never
// past the call's deadline), then the call is RESOURCE_EXHAUSTED; it never
// waits for the work.
//
// The call's stop (CallContext::stop) is a StopSource with the call's
// deadline whose stop is requested by OnCancel (the client cancelled, or the
// server's Shutdown cancelled the call after its grace): no thread watches
// the call. After the handler returns, a call whose deadline passed ends
// DEADLINE_EXCEEDED and a cancelled call CANCELLED (the work was stopped;
// its result is dropped). Every call logs one line (LogRequest).
//
// Thread safety: OnCancel may run on a gRPC thread while the handler runs on
// a worker; the StopSource is thread-safe.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "grpcpp/support/server_callback.h"
#include "server/call_context.h"
#include "server/service_env.h"

namespace palletplan {

class UnaryCall final : public grpc::ServerUnaryReactor, public CallContext {
 public:
  // The work of a call, run on a worker: fills the response (cleared by
  // `clear` on errors) and the log record.
  using Work = std::function<absl::Status()>;
  // Reads the request on the gRPC thread: the work, or the error that ends
  // the call at once.
  using Prepare = std::function<absl::StatusOr<Work>(const CallContext& call, RequestLog* log)>;

  // Starts the call: returns the reactor gRPC expects of a callback method.
  // REQUIRES: env, context and what `work` and `clear` capture outlive the
  // call (gRPC keeps the request and response until OnDone).
  static grpc::ServerUnaryReactor* Start(const char* rpc, const ServiceEnv& env,
                                         grpc::CallbackServerContext* context,
                                         const Prepare& prepare, std::function<void()> clear);

  StopToken stop() const override { return source_.token(); }
  std::optional<Clock::time_point> deadline() const override { return deadline_; }
  std::string peer() const override { return peer_; }

  void OnCancel() override { source_.RequestStop(); }
  void OnDone() override { delete this; }

 private:
  UnaryCall(const char* rpc, grpc::CallbackServerContext* context);
  // Runs the work on the calling (worker) thread, logs, finishes.
  void Run(const Work& work);
  void End(absl::Status status);

  const char* rpc_;
  std::optional<Clock::time_point> deadline_;
  std::string peer_;
  StopSource source_;
  Clock::time_point start_;
  RequestLog log_;
  std::function<void()> clear_;
};

// The handler form every unary RPC of palletd has: reads `request` (on the
// gRPC thread) and returns the work that fills `response` (on a worker).
template <typename Request, typename Response>
using UnaryHandler = absl::StatusOr<UnaryCall::Work> (*)(const ServiceEnv&, const CallContext&,
                                                         const Request&, Response*, RequestLog*);

// The body of a callback method: `return Serve("PlanPallet", *env_, context,
// request, response, HandlePlanPallet);`.
template <typename Request, typename Response>
grpc::ServerUnaryReactor* Serve(const char* rpc, const ServiceEnv& env,
                                grpc::CallbackServerContext* context, const Request* request,
                                Response* response, UnaryHandler<Request, Response> handler) {
  return UnaryCall::Start(
      rpc, env, context,
      [&env, request, response, handler](const CallContext& call,
                                         RequestLog* log) -> absl::StatusOr<UnaryCall::Work> {
        return handler(env, call, *request, response, log);
      },
      [response] { response->Clear(); });
}

}  // namespace palletplan
