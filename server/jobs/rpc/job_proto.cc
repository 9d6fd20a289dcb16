#include "server/jobs/rpc/job_proto.h"

#include "absl/status/status.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"

namespace palletplan::jobs {

v1::JobState ToProto(JobState state) {
  switch (state) {
    case JobState::kQueued: return v1::JOB_QUEUED;
    case JobState::kRunning: return v1::JOB_RUNNING;
    case JobState::kSucceeded: return v1::JOB_SUCCEEDED;
    case JobState::kFailed: return v1::JOB_FAILED;
    case JobState::kCancelled: return v1::JOB_CANCELLED;
  }
  return v1::JOB_STATE_UNSPECIFIED;
}

std::optional<JobState> JobStateFromProto(int state) {
  switch (state) {
    case v1::JOB_QUEUED: return JobState::kQueued;
    case v1::JOB_RUNNING: return JobState::kRunning;
    case v1::JOB_SUCCEEDED: return JobState::kSucceeded;
    case v1::JOB_FAILED: return JobState::kFailed;
    case v1::JOB_CANCELLED: return JobState::kCancelled;
    default: return std::nullopt;
  }
}

const char* JobStateProtoName(v1::JobState state) {
  const std::optional<JobState> s = JobStateFromProto(state);
  return s ? JobStateName(*s) : "UNSPECIFIED";
}

v1::JobKind ToProto(JobKind kind) {
  return kind == JobKind::kTruss ? v1::JOB_KIND_TRUSS : v1::JOB_KIND_PALLET;
}

v1::JobProgress ToProto(const JobProgress& p) {
  v1::JobProgress out;
  out.set_phase(p.phase);
  out.set_k(p.k);
  out.set_iteration(p.iteration);
  out.set_boxes_placed(p.boxes_placed);
  out.set_boxes_total(p.boxes_total);
  out.set_best_score(p.best_score);
  out.set_runs_done(p.runs_done);
  out.set_runs_total(p.runs_total);
  out.set_replay_done(p.replay_done);
  out.set_replay_total(p.replay_total);
  out.set_transport_direction(p.transport_direction);
  out.set_transport_g(p.transport_g);
  return out;
}

v1::JobError ToProtoError(const absl::Status& error) {
  v1::JobError out;
  if (error.ok()) return out;
  out.set_code(static_cast<int>(error.code()));
  out.set_code_name(absl::StatusCodeToString(error.code()));
  out.set_message(std::string(error.message()));
  return out;
}

v1::Job ToProto(const Job& job) {
  v1::Job out;
  out.set_job_id(job.id);
  out.set_kind(ToProto(job.kind));
  out.set_state(ToProto(job.state));
  out.set_idempotency_key(job.idempotency_key);
  out.set_client_id(job.client_id);
  *out.mutable_progress() = ToProto(job.progress);
  if (!job.error.ok()) *out.mutable_error() = ToProtoError(job.error);
  out.set_attempts(job.attempts);
  out.set_cancel_requested(job.cancel_requested);
  out.set_created_unix_ms(job.created_ms);
  out.set_started_unix_ms(job.started_ms);
  out.set_finished_unix_ms(job.finished_ms);
  out.set_updated_unix_ms(job.updated_ms);
  out.set_result_stored(job.has_result);
  out.set_result_bytes(job.result_size);
  if (!job.result.empty()) out.mutable_result()->ParseFromString(job.result);
  if (!job.request.empty()) {
    v1::JobRequest request;
    if (request.ParseFromString(job.request)) {
      if (request.has_pallet()) out.set_order_id(request.pallet().order_id());
    }
  }
  return out;
}

v1::JobEvent ToProto(const std::string& job_id, const JobUpdate& update) {
  v1::JobEvent out;
  out.set_job_id(job_id);
  out.set_state(ToProto(update.state));
  *out.mutable_progress() = ToProto(update.progress);
  if (!update.error.ok()) *out.mutable_error() = ToProtoError(update.error);
  out.set_attempts(update.attempts);
  return out;
}

std::string SerializeDeterministic(const google::protobuf::Message& message) {
  std::string out;
  {
    google::protobuf::io::StringOutputStream raw(&out);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  return out;
}

}  // namespace palletplan::jobs
