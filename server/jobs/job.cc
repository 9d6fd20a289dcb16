#include "server/jobs/job.h"

#include "nlohmann/json.hpp"

namespace palletplan::jobs {

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued: return "QUEUED";
    case JobState::kRunning: return "RUNNING";
    case JobState::kSucceeded: return "SUCCEEDED";
    case JobState::kFailed: return "FAILED";
    case JobState::kCancelled: return "CANCELLED";
  }
  return "FAILED";
}

std::optional<JobState> ParseJobState(std::string_view name) {
  for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded,
                     JobState::kFailed, JobState::kCancelled}) {
    if (name == JobStateName(s)) return s;
  }
  return std::nullopt;
}

const char* JobKindName(JobKind k) { return k == JobKind::kTruss ? "TRUSS" : "PALLET"; }

std::optional<JobKind> ParseJobKind(std::string_view name) {
  if (name == "PALLET") return JobKind::kPallet;
  if (name == "TRUSS") return JobKind::kTruss;
  return std::nullopt;
}

std::string ProgressToJson(const JobProgress& p) {
  nlohmann::json j;
  if (!p.phase.empty()) j["phase"] = p.phase;
  auto put = [&j](const char* key, auto v) {
    if (v != 0) j[key] = v;
  };
  put("k", p.k);
  put("iteration", p.iteration);
  put("boxes_placed", p.boxes_placed);
  put("boxes_total", p.boxes_total);
  put("best_score", p.best_score);
  put("runs_done", p.runs_done);
  put("runs_total", p.runs_total);
  put("replay_done", p.replay_done);
  put("replay_total", p.replay_total);
  if (!p.transport_direction.empty()) j["transport_direction"] = p.transport_direction;
  put("transport_g", p.transport_g);
  return j.is_null() ? "{}" : j.dump();
}

JobProgress ProgressFromJson(std::string_view text) {
  JobProgress p;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return p;
  auto get = [&j](const char* key, auto& out) {
    auto it = j.find(key);
    if (it != j.end() && it->is_number()) out = it->get<std::decay_t<decltype(out)>>();
  };
  if (auto it = j.find("phase"); it != j.end() && it->is_string()) p.phase = *it;
  get("k", p.k);
  get("iteration", p.iteration);
  get("boxes_placed", p.boxes_placed);
  get("boxes_total", p.boxes_total);
  get("best_score", p.best_score);
  get("runs_done", p.runs_done);
  get("runs_total", p.runs_total);
  get("replay_done", p.replay_done);
  get("replay_total", p.replay_total);
  if (auto it = j.find("transport_direction"); it != j.end() && it->is_string())
    p.transport_direction = *it;
  get("transport_g", p.transport_g);
  return p;
}

uint64_t RequestHash(std::string_view request) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : request) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace palletplan::jobs
