// One truss job file through the truss pipeline the way palletd serves it:
// read, build, PlanTruss, physics replay of every bin, independent of gRPC.
// Shared by palletbench (truss jobs among its inputs) and truss_bench.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "physics/truss_replay.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::bench {

struct TrussRun {
  std::string name;  // file stem
  truss::TrussJob job;
  truss::TrussPlan plan;
  double plan_s = 0, replay_s = 0, total_s = 0;  // wall, total includes reading
  double cpu_s = 0;  // process CPU time of the whole run (all threads)
  int in_bin = 0, in_buffer = 0, not_placed = 0, stable_bins = 0;
};

// True when the file is a JSON object with `parts` and `bins` (a truss job).
bool IsTrussJobFile(const std::string& path);

// Runs the file; `verify` = replay the bins. Errors: reading / validation.
absl::StatusOr<TrussRun> RunTrussJobFile(const std::string& path, bool verify,
                                         const physics::TrussReplayParams& replay = {});

// CSV header and line for truss_summary.csv: job, parts, in_bin, in_buffer,
// not_placed, bins_stable, plan_ms, replay_ms, total_ms, cpu_ms, then per bin
// (truss: left overall vol / in-bin vol / in-bin density / overall density,
// right the same, verdict).
std::string TrussCsvHeader();
std::string TrussCsvLine(const TrussRun& run);

}  // namespace palletplan::bench
