// palletd as an object: starts the gRPC server with every service of
// services.cc, the health service (grpc.health.v1) and reflection, and shuts
// it down gracefully. Used by server/main.cc and by the in-process tests.
//
// Thread safety: Shutdown() and the accessors may be called from any thread;
// Shutdown() at most once is effective.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/server.h"
#include "server/server_options.h"
#include "server/service_env.h"
#include "server/services.h"
#include "server/worker_pool.h"

namespace palletplan {

class PalletServer {
 public:
  // Binds `options.listen` and starts serving. Errors: UNAVAILABLE when the
  // address cannot be bound; what RegisterServices() returns.
  static absl::StatusOr<std::unique_ptr<PalletServer>> Start(const ServerOptions& options);
  // Shuts down with no grace period if Shutdown() was not called.
  ~PalletServer();
  PalletServer(const PalletServer&) = delete;
  PalletServer& operator=(const PalletServer&) = delete;

  int port() const { return port_; }
  // "host:port" actually bound (port 0 replaced by the chosen one).
  std::string address() const { return address_; }
  // Plans / replays admitted to the worker pool right now.
  int plans_in_flight() const { return pool_->admitted(); }
  const ServerOptions& options() const { return env_.options; }

  // Health NOT_SERVING, new plans refused, running calls get `grace` to
  // finish and are then cancelled (their planners stop within 100 ms);
  // returns when every call has ended.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  PalletServer() = default;

  ServiceEnv env_;
  std::unique_ptr<WorkerPool> pool_;
  ServiceRegistry registry_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::string address_;
  std::once_flag shutdown_once_;
};

}  // namespace palletplan
