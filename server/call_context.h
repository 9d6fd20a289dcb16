// What a handler needs to know about the call it serves, behind an interface
// so handlers can be tested with a fake; GrpcCallContext is the real one.
//
// Thread safety: IsCancelled() and deadline() may be called from any thread
// while the call is open.
#pragma once

#include <chrono>
#include <optional>

#include "absl/status/status.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/status.h"

namespace palletplan {

class CallContext {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~CallContext() = default;
  // True once the client cancelled or the deadline passed.
  virtual bool IsCancelled() const = 0;
  // The call's deadline on the steady clock; nullopt = none.
  virtual std::optional<Clock::time_point> deadline() const = 0;
  // The client's address, for logs ("" when unknown).
  virtual std::string peer() const { return ""; }
};

// REQUIRES: `context` outlives this object.
class GrpcCallContext : public CallContext {
 public:
  explicit GrpcCallContext(grpc::ServerContext* context);
  bool IsCancelled() const override;
  std::optional<Clock::time_point> deadline() const override { return deadline_; }
  std::string peer() const override;

 private:
  grpc::ServerContext* context_;
  std::optional<Clock::time_point> deadline_;
};

// absl::Status -> grpc::Status, same code and message.
grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace palletplan
