// Durable jobs: the job record every JobStore keeps and the JobRunner runs.
//
// A job is an opaque request (the serialized palletplan.v1.JobRequest: a
// whole order, a pallet order or a truss job) plus its lifecycle. The store and the runner
// never look inside the request or the result bytes; palletd's work function
// does. No gRPC, no protobuf here.
//
// Lifecycle:
//   QUEUED --claim--> RUNNING --work ok--> SUCCEEDED
//     |                  |  \--work error--> FAILED (error kept)
//     |                  |  \--cancel-----> CANCELLED
//     |                  \--crash / lease expiry / shutdown--> QUEUED (attempt kept)
//     \--cancel--> CANCELLED
// SUCCEEDED, FAILED and CANCELLED are terminal: a terminal job never changes
// again (until it is pruned).
#pragma once

#include "app/operation.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace palletplan::jobs {

enum class JobState { kQueued = 0, kRunning = 1, kSucceeded = 2, kFailed = 3, kCancelled = 4 };

// "QUEUED", "RUNNING", "SUCCEEDED", "FAILED", "CANCELLED".
const char* JobStateName(JobState s);
// Inverse of JobStateName; nullopt for anything else.
std::optional<JobState> ParseJobState(std::string_view name);
inline bool IsTerminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}

// What the request bytes hold.
enum class JobKind { kPallet = 0, kTruss = 1, kOrder = 2 };
const char* JobKindName(JobKind k);  // "PALLET", "TRUSS", "ORDER"
std::optional<JobKind> ParseJobKind(std::string_view name);

// Progress of a running job, as the watchers see it: what its operation
// reports (app/operation.h).
using JobProgress = app::Progress;

// JSON text of `p` (the store's column format) and back. Unknown keys are
// ignored, missing ones stay 0; malformed text gives an empty progress.
std::string ProgressToJson(const JobProgress& p);
JobProgress ProgressFromJson(std::string_view json);

// Milliseconds since the Unix epoch (system clock). 0 = not happened yet.
using TimestampMs = int64_t;

struct Job {
  std::string id;               // "j" + 16 hex digits, assigned by the store
  std::string idempotency_key;  // empty = none
  std::string client_id;        // who submitted (per-client queue limit)
  JobKind kind = JobKind::kPallet;
  std::string request;          // opaque request bytes (serialized JobRequest)
  uint64_t request_hash = 0;    // RequestHash(request)
  JobState state = JobState::kQueued;

  // FAILED: why. OK in every other state.
  absl::Status error;
  // SUCCEEDED (and CANCELLED when the work returned a partial result): the
  // opaque result bytes (serialized JobResult: full plan + report). Empty
  // when not loaded (JobStore::Get with_result = false) or none.
  std::string result;
  bool has_result = false;      // a result is stored (even if not loaded)
  int64_t result_size = 0;      // bytes of the stored result

  JobProgress progress;         // last persisted snapshot
  int attempts = 0;             // times the job was claimed (started)
  bool cancel_requested = false;

  // Claim: the worker that owns a RUNNING job and until when (see
  // job_store.h). Empty / 0 in every other state.
  std::string lease_owner;
  TimestampMs lease_expires_ms = 0;

  TimestampMs created_ms = 0;
  TimestampMs started_ms = 0;   // last claim
  TimestampMs finished_ms = 0;  // reached a terminal state
  TimestampMs updated_ms = 0;   // any change
};

// 64-bit FNV-1a of the request bytes. Only a fast pre-filter: stores compare
// the full bytes before they call two requests equal.
uint64_t RequestHash(std::string_view request);

}  // namespace palletplan::jobs
