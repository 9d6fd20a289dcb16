// The one place where palletd's gRPC services are created. A new service
// (TrussService, SequenceService, JobService) adds one block to
// RegisterServices() in services.cc.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "grpcpp/impl/codegen/service_type.h"
#include "server/service_env.h"

namespace palletplan {

// Collects the services palletd serves. Owns them; PalletServer registers
// them with gRPC, reports each `health_name` SERVING on the health service,
// and calls the shutdown hooks (in reverse order) after gRPC has stopped.
class ServiceRegistry {
 public:
  // `health_name`: the service's full name, e.g. "palletplan.v1.PalletService".
  void Add(std::unique_ptr<grpc::Service> service, std::string health_name) {
    services_.push_back(std::move(service));
    health_names_.push_back(std::move(health_name));
  }
  // Runs after gRPC's Shutdown returned (no call is running any more).
  void OnShutdown(std::function<void()> hook) { hooks_.push_back(std::move(hook)); }

  const std::vector<std::unique_ptr<grpc::Service>>& services() const { return services_; }
  const std::vector<std::string>& health_names() const { return health_names_; }
  void RunShutdownHooks() {
    for (auto it = hooks_.rbegin(); it != hooks_.rend(); ++it) (*it)();
    hooks_.clear();
  }

 private:
  std::vector<std::unique_ptr<grpc::Service>> services_;
  std::vector<std::string> health_names_;
  std::vector<std::function<void()>> hooks_;
};

// Creates every service. REQUIRES: `env` outlives the registry's services.
// Errors (e.g. a job store that cannot be opened) stop palletd at start.
absl::Status RegisterServices(const ServiceEnv* env, ServiceRegistry* registry);

}  // namespace palletplan
