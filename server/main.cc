// palletd: the palletplan gRPC server.
//
//   palletd [--listen 127.0.0.1:50051] [--workers N] [--max-boxes N] ...
//
// Prints "palletd listening on HOST:PORT" on stdout once it serves (with the
// port it chose when --listen has port 0). SIGTERM / SIGINT: health goes
// NOT_SERVING, running calls get --grace-ms to finish, then palletd exits 0.
// Exit codes: 0 clean shutdown, 1 cannot start, 2 bad flags.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <pthread.h>

#include "CLI/CLI.hpp"
#include "server/job_flags.h"
#include "server/server.h"
#include "server/server_options.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

int main(int argc, char** argv) {
  palletplan::ServerOptions options;
  CLI::App app{"palletd: pallet planning and physics verification over gRPC"};
  int grace_ms = static_cast<int>(options.grace_period.count());
  app.add_option("--listen", options.listen, "host:port to listen on; port 0 picks a free one")
      ->capture_default_str();
  using palletplan::AddNumberFlag;
  AddNumberFlag(app, "--workers", options.workers, "worker threads running plans",
                CLI::Range(1, 256));
  AddNumberFlag(app, "--max-concurrent-plans", options.max_concurrent_plans,
                "plans admitted at once, running or waiting (0 = --workers)",
                CLI::NonNegativeNumber);
  AddNumberFlag(app, "--queue-wait-ms", options.queue_wait_ms,
                "how long a call waits for a plan slot before RESOURCE_EXHAUSTED",
                CLI::Range(0, 600000));
  AddNumberFlag(app, "--plan-threads", options.plan_threads,
                "threads of one plan's k sweep (0 = cores / workers)", CLI::NonNegativeNumber);
  AddNumberFlag(app, "--max-boxes", options.max_boxes, "most boxes per order / plan",
                CLI::PositiveNumber);
  AddNumberFlag(app, "--max-case-types", options.max_case_types, "most items per order",
                CLI::PositiveNumber);
  AddNumberFlag(app, "--max-message-bytes", options.max_message_bytes,
                "largest request accepted, bytes", CLI::Range(1024, 1 << 30));
  AddNumberFlag(app, "--grace-ms", grace_ms, "on SIGTERM, time running calls get to finish, ms",
                CLI::NonNegativeNumber);
  palletplan::jobs::AddJobFlags(app, &options.jobs);
  app.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error, critical, off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  options.grace_period = std::chrono::milliseconds(grace_ms);
  // Logs go to stderr; stdout carries only the "listening" line.
  spdlog::set_default_logger(spdlog::stderr_color_mt("palletd"));
  spdlog::set_level(spdlog::level::from_str(options.log_level));

  // Block the signals before gRPC starts its threads, so that only the
  // sigwait below receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = palletplan::PalletServer::Start(options);
  if (!server.ok()) {
    spdlog::critical("palletd: {}", server.status().ToString());
    return absl::IsInvalidArgument(server.status()) ? 2 : 1;
  }
  std::cout << "palletd listening on " << (*server)->address() << std::endl;

  int signal = 0;
  sigwait(&signals, &signal);
  spdlog::info("palletd: received {}", signal == SIGTERM ? "SIGTERM" : "SIGINT");
  (*server)->Shutdown(options.grace_period);
  return 0;
}
