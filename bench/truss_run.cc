#include "bench/truss_run.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_format.h"
#include "bench/csv.h"
#include "planner/truss/truss_json.h"

namespace palletplan::bench {

bool IsTrussJobFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  return truss::LooksLikeTrussJob(ss.str());
}

absl::StatusOr<TrussRun> RunTrussJobFile(const std::string& path, bool verify,
                                         const physics::TrussReplayParams& replay) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  TrussRun run;
  run.name = std::filesystem::path(path).stem().string();
  absl::StatusOr<truss::RawTrussJob> raw = truss::ReadTrussJobFile(path);
  if (!raw.ok()) return raw.status();
  absl::StatusOr<truss::TrussJob> job = truss::BuildTrussJob(*raw);
  if (!job.ok()) return job.status();
  run.job = std::move(*job);
  const auto t1 = Clock::now();
  run.plan = truss::PlanTruss(run.job);
  const auto t2 = Clock::now();
  if (verify) {
    if (absl::Status s = physics::VerifyTrussPlan(run.job, &run.plan, replay); !s.ok()) return s;
  }
  const auto t3 = Clock::now();
  run.plan_s = std::chrono::duration<double>(t2 - t1).count();
  run.replay_s = std::chrono::duration<double>(t3 - t2).count();
  run.total_s = std::chrono::duration<double>(t3 - t0).count();
  run.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  for (const truss::PartPlacement& p : run.plan.parts) {
    run.in_bin += p.status == truss::PartStatus::kInBin;
    run.in_buffer += p.status == truss::PartStatus::kInBuffer;
    run.not_placed += p.status == truss::PartStatus::kNotPlaced;
  }
  for (const truss::TrussBin& b : run.plan.bins) run.stable_bins += b.verification.verdict == Verdict::kStable;
  return run;
}

std::string TrussCsvHeader() {
  return "job,parts,in_bin,in_buffer,not_placed,bins_stable,plan_ms,replay_ms,total_ms,cpu_ms,"
         "bins(truss:Lvol/Lin_vol/Lin_den/Lden|Rvol/Rin_vol/Rin_den/Rden:verdict)";
}

std::string TrussCsvLine(const TrussRun& r) {
  std::string line = absl::StrFormat(
      "%s,%d,%d,%d,%d,%d/%d,%.3f,%.3f,%.3f,%.3f,", CsvField(r.name), r.plan.parts.size(), r.in_bin,
      r.in_buffer, r.not_placed, r.stable_bins, r.plan.bins.size(), r.plan_s * 1e3,
      r.replay_s * 1e3, r.total_s * 1e3, r.cpu_s * 1e3);
  std::string bins;  // one field: the bins, space-separated
  for (size_t i = 0; i < r.plan.bins.size(); ++i) {
    const truss::TrussBin& b = r.plan.bins[i];
    auto side = [](const truss::SideMetrics& m) {
      return absl::StrFormat("%.1f/%.1f/%.1f/%.1f", 100 * m.overall_volume_utilisation,
                             100 * m.in_bin_volume_utilisation, 100 * m.in_bin_packing_density,
                             100 * m.overall_packing_density);
    };
    bins += absl::StrFormat("%s%s:%s|%s:%s", i ? " " : "", b.truss_id, side(b.left),
                            side(b.right), VerdictName(b.verification.verdict));
  }
  line += CsvField(bins);
  return line;
}

}  // namespace palletplan::bench
