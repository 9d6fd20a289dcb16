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

// TLS, mTLS and who may call (server/auth.h). Files are PEM; the clients
// file is docs/FORMATS.md "Clients file". Empty = not used.
struct AuthOptions {
  std::string tls_cert;      // the server's certificate chain (--tls-cert)
  std::string tls_key;       // its private key (--tls-key)
  std::string client_ca;     // mTLS: client certificates must chain to it (--client-ca)
  std::string clients_file;  // bearer tokens -> client, role (--clients-file)
  // Plaintext on an address that is not loopback (--insecure). Without it
  // palletd refuses to start there without TLS.
  bool insecure = false;
};

struct ServerOptions {
  // host:port to listen on. Port 0 picks a free port (PalletServer::port()).
  std::string listen = "127.0.0.1:50051";

  AuthOptions auth;

  // Threads of the worker pool that runs plans and replays. 0 = 2.
  int workers = 2;
  // Calls admitted at once: running, or queued for a worker (fair between
  // clients). Over it a call is RESOURCE_EXHAUSTED at once. 0 = workers + 16.
  int max_concurrent_plans = 0;
  // Calls of one client queued at once (over it RESOURCE_EXHAUSTED at once,
  // so one client cannot fill the queue). 0 = half the queue, at least 1.
  int max_queued_per_client = 0;
  // The longest a queued call waits for a worker before RESOURCE_EXHAUSTED,
  // ms; a call never waits past its own deadline (DEADLINE_EXCEEDED).
  int queue_wait_ms = 30000;
  // Threads of one plan's k sweep. 0 = max(1, hardware threads / workers).
  // Does not change the result (the planner is deterministic).
  int plan_threads = 0;

  // Limits of one order / plan (RESOURCE_EXHAUSTED above them).
  int64_t max_boxes = 5000;        // sum of quantities; placements of a plan
  int64_t max_case_types = 500;    // items of an order
  int max_message_bytes = 4 << 20; // received message size (gRPC enforces it)

  // gRPC's resource quota: memory of the transport's buffers (a connection
  // whose buffers pass it has its calls cancelled before they grow further)
  // and the threads of the synchronous services. gRPC 1.51 buffers a whole
  // message before its size check, so this, not max_message_bytes, bounds
  // what oversize requests cost: 16 requests of max_message_bytes fit.
  int64_t max_memory_bytes = 64LL << 20;
  int max_threads = 64;
  // WatchJob streams open at once; over it RESOURCE_EXHAUSTED at once.
  int max_watch_streams = 2000;
  // Threads that run the job RPCs' store reads and writes (SubmitJob,
  // GetJob, CancelJob, ListJobs), off gRPC's threads.
  int store_threads = 4;

  // On SIGTERM/SIGINT: health NOT_SERVING and queued calls UNAVAILABLE at
  // once; running calls and running jobs then share this one grace period,
  // after which they are cancelled (jobs go back to the queue).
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
