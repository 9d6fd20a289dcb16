// What a handler needs to know about the call it serves, behind an interface
// so handlers can be tested with a fake; UnaryCall (unary_call.h) is the real
// one on gRPC's callback API.
//
// Thread safety: every method may be called from any thread while the call
// is open.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "app/caller.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/status.h"
#include "planner/stop_token.h"

namespace palletplan {

class CallContext {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~CallContext() = default;
  // Stops when the client cancels (gRPC's OnCancel), at the call's deadline
  // (StopReason::kDeadline) or when the server shuts down. The work of the
  // call polls it (planner, replay: within 100 ms).
  virtual StopToken stop() const = 0;
  // The call's deadline on the steady clock; nullopt = none.
  virtual std::optional<Clock::time_point> deadline() const = 0;
  // The client's address, for logs ("" when unknown).
  virtual std::string peer() const { return ""; }
  // Who calls (server/auth.h): the identity the handler acts for.
  virtual const Caller& caller() const {
    static const Caller anonymous = AnonymousCaller();
    return anonymous;
  }
};

// The call's deadline on the steady clock (gRPC reports "none" as a time far
// in the future).
std::optional<CallContext::Clock::time_point> SteadyDeadline(
    const grpc::ServerContextBase& context);

// absl::Status -> grpc::Status, same code and message: the one converter.
grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace palletplan
