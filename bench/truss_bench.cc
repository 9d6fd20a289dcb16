// truss_bench: the truss placer + bin replay on truss job files, timed.
//
//   truss_bench JOB.json... [--repeat N] [--no-verify] [--threads T] [--out DIR]
//
// Prints one CSV line per file (bench/truss_run.h) with the median of N runs'
// times (plan, replay, total incl. reading the file); with --out writes
// DIR/<name>.plan.json (docs/FORMATS.md truss plan) and DIR/truss_summary.csv.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "bench/csv.h"
#include "bench/truss_run.h"
#include "planner/truss/truss_json.h"

int main(int argc, char** argv) {
  using namespace palletplan;
  CLI::App app{"truss_bench: truss placer and bin replay on truss job files"};
  std::vector<std::string> files;
  std::string out_dir;
  int repeat = 5;
  bool no_verify = false;
  physics::TrussReplayParams replay;
  app.add_option("jobs", files, "truss job files (docs/FORMATS.md)")->required();
  app.add_option("--repeat", repeat, "runs per file; times are the median")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--threads", replay.threads, "bins replayed at once (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  app.add_option("--out", out_dir, "write plans and truss_summary.csv here");
  app.add_flag("--no-verify", no_verify, "skip the physics replay");
  CLI11_PARSE(app, argc, argv);
  repeat = std::max(1, repeat);

  std::ofstream csv;
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    csv.open(std::filesystem::path(out_dir) / "truss_summary.csv");
    csv << bench::TrussCsvHeader() << "\n";
  }
  std::cout << bench::TrussCsvHeader() << std::endl;
  int failures = 0;
  for (const std::string& f : files) {
    std::vector<bench::TrussRun> runs;
    bool failed = false;
    for (int i = 0; i < repeat; ++i) {
      absl::StatusOr<bench::TrussRun> run = bench::RunTrussJobFile(f, !no_verify, replay);
      if (!run.ok()) {
        const std::string line = bench::CsvErrorLine(std::filesystem::path(f).stem().string(),
                                                      run.status().ToString());
        std::cout << line << std::endl;
        if (csv.is_open()) csv << line << "\n";
        failed = true;
        break;
      }
      runs.push_back(std::move(*run));
    }
    if (failed) {
      ++failures;
      continue;
    }
    auto median = [&](double bench::TrussRun::*field) {
      std::vector<double> v;
      for (const auto& r : runs) v.push_back(r.*field);
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    bench::TrussRun& r = runs.front();
    r.plan_s = median(&bench::TrussRun::plan_s);
    r.replay_s = median(&bench::TrussRun::replay_s);
    r.total_s = median(&bench::TrussRun::total_s);
    r.cpu_s = median(&bench::TrussRun::cpu_s);
    const std::string line = bench::TrussCsvLine(r);
    std::cout << line << std::endl;
    if (csv.is_open()) {
      csv << line << "\n";
      std::ofstream plan(std::filesystem::path(out_dir) / (r.name + ".plan.json"));
      plan << truss::TrussPlanToJson(r.job, r.plan) << "\n";
    }
    for (const truss::TrussBin& b : r.plan.bins) {
      if (!no_verify && b.verification.verdict != Verdict::kStable) {
        std::cerr << r.name << ": bin of " << b.truss_id << " " << VerdictName(b.verification.verdict) << ": "
                  << b.verification.reason << " (first moved: " << b.verification.first_moved_part
                  << ", max " << b.verification.max_displacement_mm << " mm, "
                  << b.verification.max_rotation_deg << " deg)\n";
      }
    }
  }
  return failures == 0 ? 0 : 1;
}
