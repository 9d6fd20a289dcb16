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
  // Plans / replays admitted to the worker pool right now (running or
  // queued), and running.
  int plans_in_flight() const { return pool_->admitted(); }
  int plans_running() const { return pool_->running(); }
  const ServerOptions& options() const { return env_.options; }

  // One grace period for everything: health NOT_SERVING at once (and
  // visible to health checks during the grace), queued calls UNAVAILABLE at
  // once, new calls and jobs refused (UNAVAILABLE), watches ended; running
  // calls and running jobs then have `grace` to finish, after which the calls
  // are cancelled (their work stops within 100 ms) and the jobs re-queued.
  // Returns when every call and job has ended.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  PalletServer() = default;

  ServiceEnv env_;
  Authenticator auth_;
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<WorkerPool> store_pool_;
  ServiceRegistry registry_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::string address_;
  std::once_flag shutdown_once_;
};

}  // namespace palletplan
