// palletbench: plans order files in-process, the way palletd would, and
// writes DIR/<name>.plan.json (docs/FORMATS.md plan shape, with the replay report)
// and DIR/summary.csv:
//   order, boxes ordered, stacked, density, avg box support, avg face
//   contacts, seconds, peak RSS, then verdict, replay seconds, checker errors,
//   best k, robot-packable, volume utilisation (box volume over the
//   pallet's length x width x max load height, the container measure of the
//   BR benchmarks), attempts (plans made: > 1 when the replay safety net
//   re-planned an UNSTABLE plan; `seconds` and `replay_s` are the returned
//   plan's) and total_s (the whole pipeline, every attempt).
// Each order runs in a child process so that its peak RSS is its own.
// Truss jobs (files with `parts` and `bins`, docs/FORMATS.md) among the inputs go
// through the truss placer and the bin replay instead (bench/truss_run.h):
// DIR/<name>.plan.json is the truss plan, the line goes to DIR/truss_summary.csv.
//
//   palletbench ORDER.json... --out DIR [planner options]
// Every option of the option tables is a flag with palletctl's name
// (`--resolution`, `--k-fixed`, ..., docs/OPTIONS.md); the older names
// (`--resolution-mm`, `--k`, `--no-transport`, ...) still work.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_format.h"
#include "bench/csv.h"
#include "bench/truss_run.h"
#include "planner/metrics.h"
#include "planner/order.h"
#include "planner/plan_checker.h"
#include "planner/status.h"
#include "planner/truss/truss_json.h"
#include "api/option_flags.h"
#include "app/operations.h"
#include "app/pipeline.h"
#include "physics/replay_options.h"
#include "planner/beam_search_options.h"
#include "api/plan_files.h"

namespace palletplan {
namespace {

// The summary fields of one order after its name, up to and with `seconds`
// (`head`) and after peak RSS (`tail`), or the error. Runs in the child.
struct OrderFields {
  std::string head, tail;
};
absl::StatusOr<OrderFields> RunOrder(const std::string& path, const std::string& out_dir,
                                     const PipelineOptions& options) {
  const std::string name = std::filesystem::path(path).stem().string();
  ASSIGN_OR_RETURN(const RawOrder raw, ReadOrderFile(path));
  OrderLimits limits;
  limits.max_boxes = 100000;
  ASSIGN_OR_RETURN(const Order order, BuildOrder(raw, limits));
  const auto start = std::chrono::steady_clock::now();
  ASSIGN_OR_RETURN(const VerifiedPlan result, app::PlanPallet(order, options, StopToken()));
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Plan& plan = result.plan;
  const physics::StabilityReport& report = result.report;
  const std::vector<std::string> errors = CheckPlan(order, plan);
  for (const std::string& e : errors) std::cerr << name << ": check: " << e << "\n";
  const std::string out = (std::filesystem::path(out_dir) / (name + ".plan.json")).string();
  RETURN_IF_ERROR(WritePlanFile(out, result));
  const PlanMetrics& m = plan.metrics;
  OrderFields f;
  f.head = absl::StrFormat("%d,%d,%.4f,%.3f,%.3f,%.3f", m.boxes_ordered, m.boxes_stacked,
                           m.stack_density, m.avg_box_support, m.avg_face_contacts, m.runtime_s);
  f.tail = absl::StrFormat("%s,%.3f,%d,%d,%s,%.4f,%d,%.3f", physics::VerdictName(report.verdict),
                           report.wall_s, errors.size(), plan.best_k,
                           plan.robot_packable ? "yes" : "no", Utilisation(plan), result.attempts.size(),
                           total_s);
  return f;
}

// Runs RunOrder in a child; returns the order's summary line with the child's
// peak RSS (MiB) after `seconds`, or its error line. `failed` is set on errors.
std::string RunInChild(const std::string& path, const std::string& out_dir,
                       const PipelineOptions& options, bool* failed) {
  const std::string name = std::filesystem::path(path).stem().string();
  *failed = true;
  int fds[2];
  if (pipe(fds) != 0) return bench::CsvErrorLine(name, "pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    // "+head\ntail" or "-error".
    const absl::StatusOr<OrderFields> f = RunOrder(path, out_dir, options);
    const std::string msg = f.ok() ? "+" + f->head + "\n" + f->tail : "-" + f.status().ToString();
    if (write(fds[1], msg.data(), msg.size()) < 0) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  std::string msg;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, n);
  close(fds[0]);
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || msg.empty())
    return bench::CsvErrorLine(name, "child crashed");
  if (msg[0] != '+') return bench::CsvErrorLine(name, msg.substr(1));
  const size_t nl = msg.find('\n');
  *failed = false;
  return absl::StrFormat("%s,%s,%.1f,%s", bench::CsvField(name), msg.substr(1, nl - 1),
                         usage.ru_maxrss / 1024.0, msg.substr(nl + 1));
}

}  // namespace
}  // namespace palletplan

int main(int argc, char** argv) {
  using namespace palletplan;
  CLI::App app{"palletbench: plan order files in-process and summarise"};
  std::vector<std::string> files;
  std::string out_dir;
  PipelineOptions options;
  app.add_option("orders", files, "order files (docs/FORMATS.md pallet order JSON)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  // Every option of the tables (docs/OPTIONS.md), with palletctl's names and
  // the older palletbench spellings; --threads too (a server setting there).
  OptionFlags<BeamSearchParams> beam_flags;
  OptionFlags<PipelineOptions> pipeline_flags;
  OptionFlags<physics::ReplayParams> replay_flags;
  beam_flags.Add(&app, BeamSearchOptions(), "Planner options", {}, /*bench_aliases=*/true,
                 /*api_only=*/false);
  pipeline_flags.Add(&app, PipelineOptionTable(), "Pipeline options", {}, true);
  replay_flags.Add(&app, physics::ReplayOptions(), "Replay options", {}, true);
  CLI11_PARSE(app, argc, argv);
  beam_flags.ApplyTo(&options.beam);
  pipeline_flags.ApplyTo(&options);
  replay_flags.ApplyTo(&options.replay);
  for (const absl::Status& s :
       {ValidateOptions(BeamSearchOptions(), options.beam, "--"),
        ValidateOptions(PipelineOptionTable(), options, "--"),
        ValidateOptions(physics::ReplayOptions(), options.replay, "--")}) {
    if (!s.ok()) {
      std::cerr << s.message() << "\n";
      return 2;
    }
  }
  std::filesystem::create_directories(out_dir);
  std::ofstream csv(std::filesystem::path(out_dir) / "summary.csv");
  const std::string header =
      "order,boxes_ordered,stacked,density,avg_box_support,avg_face_contacts,seconds,peak_rss_mib,"
      "verdict,replay_s,check_errors,best_k,robot_packable,utilisation,attempts,total_s";
  csv << header << "\n";
  std::cout << header << std::endl;
  int failures = 0;
  std::ofstream truss_csv;  // opened at the first truss job
  for (const std::string& f : files) {
    if (bench::IsTrussJobFile(f)) {
      if (!truss_csv.is_open()) {
        truss_csv.open(std::filesystem::path(out_dir) / "truss_summary.csv");
        truss_csv << bench::TrussCsvHeader() << "\n";
        std::cout << bench::TrussCsvHeader() << std::endl;
      }
      absl::StatusOr<bench::TrussRun> run = bench::RunTrussJobFile(f, options.verify);
      std::string line;
      if (!run.ok()) {
        ++failures;
        line = bench::CsvErrorLine(std::filesystem::path(f).stem().string(),
                                   run.status().ToString());
      } else {
        line = bench::TrussCsvLine(*run);
        std::ofstream(std::filesystem::path(out_dir) / (run->name + ".plan.json"))
            << truss::TrussPlanToJson(run->job, run->plan) << "\n";
      }
      truss_csv << line << "\n";
      truss_csv.flush();
      std::cout << line << std::endl;
      continue;
    }
    bool failed = false;
    const std::string line = RunInChild(f, out_dir, options, &failed);
    failures += failed;
    csv << line << "\n";
    csv.flush();
    std::cout << line << std::endl;
  }
  return failures == 0 ? 0 : 1;
}
