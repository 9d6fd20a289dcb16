// palletctl health [--service NAME]: asks palletd's standard grpc.health.v1
// service and prints the serving status (SERVING, NOT_SERVING, ...).
// Exit: 0 SERVING, 5 NOT_SERVING / unreachable / deadline, 1 other.
// Docker's HEALTHCHECK runs this.
#include <iostream>
#include <memory>

#include "clients/palletctl/common.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace palletplan::palletctl {
namespace {

constexpr double kDefaultDeadlineS = 5;

int RunHealth(const GlobalOptions& global, const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(MakeChannel(global));
  grpc::ClientContext context;
  SetDeadline(context, global.DeadlineOr(kDefaultDeadlineS));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return ReportRpcError(global, "Health.Check", status);

  const std::string name =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  const ExitCode code =
      response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kOk : kUnreachable;
  if (global.json) {
    PrintJson({{"server", global.server},
               {"service", service},
               {"status", name},
               {"exit_code", static_cast<int>(code)}});
  } else {
    std::cout << name << "\n";
  }
  return code;
}

}  // namespace

Command RegisterHealthCommand(CLI::App& root, const GlobalOptions& global) {
  auto service = std::make_shared<std::string>();
  CLI::App* sub = root.add_subcommand(
      "health", "Ask palletd's grpc.health.v1 service; prints SERVING or NOT_SERVING.");
  sub->add_option("--service", *service,
                  "service name to ask about (default \"\": the whole server)");
  return {sub, [&global, service] { return RunHealth(global, *service); }};
}

}  // namespace palletplan::palletctl
