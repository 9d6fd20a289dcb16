// palletd's configuration: flags fill this struct (server/main.cc); the
// server and the handlers read it. Every default is written here.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "app/operation.h"
#include "app/pipeline.h"
#include "jobs/job_service_options.h"

namespace palletplan {

struct ServerOptions {
  // host:port to listen on. Port 0 picks a free port (PalletServer::port()).
  std::string listen = "127.0.0.1:50051";

  // Threads of the worker pool that runs plans and replays. 0 = 2.
  int workers = 2;
  // Plans admitted at once (running or waiting for a worker). 0 = workers.
  int max_concurrent_plans = 0;
  // How long a call waits for admission before RESOURCE_EXHAUSTED, ms.
  int queue_wait_ms = 100;
  // Threads of one plan's k sweep. 0 = max(1, hardware threads / workers).
  // Does not change the result (the planner is deterministic).
  int plan_threads = 0;

  // Limits of one order / plan (RESOURCE_EXHAUSTED above them).
  int64_t max_boxes = 5000;        // sum of quantities; placements of a plan
  int64_t max_case_types = 500;    // items of an order
  int max_message_bytes = 4 << 20; // received message size (gRPC enforces it)

  // On SIGTERM/SIGINT: running calls get this long to finish, then are
  // cancelled.
  std::chrono::milliseconds grace_period{5000};

  // spdlog level name: trace, debug, info, warn, error, critical, off.
  std::string log_level = "info";

  // Server-side defaults of every request's pipeline options.
  PipelineOptions pipeline_defaults;

  // Durable jobs (palletplan.v1.JobService): store, job workers, limits.
  jobs::JobServiceOptions jobs;

  // The limits of one request, from the fields above (max_boxes also bounds
  // a plan's placements and a truss job's parts), for every door alike.
  app::Limits limits() const {
    app::Limits l;
    l.order.max_boxes = max_boxes;
    l.order.max_case_types = max_case_types;
    l.max_plan_boxes = max_boxes;
    l.max_truss_parts = max_boxes;
    return l;
  }
};

// Fills the 0 = automatic fields (workers, max_concurrent_plans,
// plan_threads) and clips the others to sane values.
ServerOptions SanitizeServerOptions(ServerOptions options);

}  // namespace palletplan
