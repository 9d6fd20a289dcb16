// palletbench: plans order files in-process, the way palletd would, and
// writes DIR/<name>.plan.json (FORMATS.md plan shape, with the replay report)
// and DIR/summary.csv:
//   order, boxes ordered, stacked, density, avg box support, avg face
//   contacts, seconds, peak RSS, then verdict, replay seconds, checker errors,
//   best k, robot-packable, volume utilisation (box volume over the
//   pallet's length x width x max load height, the container measure of the
//   BR benchmarks), attempts (plans made: > 1 when the replay safety net
//   re-planned an UNSTABLE plan; `seconds` and `replay_s` are the returned
//   plan's) and total_s (the whole pipeline, every attempt).
// Each order runs in a child process so that its peak RSS is its own.
// Truss jobs (files with `parts` and `bins`, FORMATS.md) among the inputs go
// through the truss placer and the bin replay instead (bench/truss_run.h):
// DIR/<name>.plan.json is the truss plan, the line goes to DIR/truss_summary.csv.
//
//   palletbench ORDER.json... --out DIR [planner options]
// Options that palletctl plan also has carry its names (`--resolution`,
// `--k-fixed`, ...); the older names (`--resolution-mm`, `--k`, ...) still work.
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
#include "planner/sequence/loading_sequence.h"
#include "planner/truss/truss_json.h"
#include "server/pipeline.h"
#include "server/plan_files.h"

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
  ASSIGN_OR_RETURN(const VerifiedPlan result, PlanAndVerify(order, options));
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Plan& plan = result.plan;
  const physics::StabilityReport& report = result.report;
  const std::vector<std::string> errors = CheckPlan(order, plan);
  for (const std::string& e : errors) std::cerr << name << ": check: " << e << "\n";
  const std::string out = (std::filesystem::path(out_dir) / (name + ".plan.json")).string();
  RETURN_IF_ERROR(WritePlanFile(out, plan, report));
  const PlanMetrics& m = plan.metrics;
  OrderFields f;
  f.head = absl::StrFormat("%d,%d,%.4f,%.3f,%.3f,%.3f", m.boxes_ordered, m.boxes_stacked,
                           m.stack_density, m.avg_box_support, m.avg_face_contacts, m.runtime_s);
  f.tail = absl::StrFormat("%s,%.3f,%d,%d,%s,%.4f,%d,%.3f", physics::VerdictName(report.verdict),
                           report.wall_s, errors.size(), plan.best_k,
                           plan.robot_packable ? "yes" : "no", Utilisation(plan), plan.attempts,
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
  BeamSearchParams& b = options.beam;
  std::string robot = "one-sided";
  bool no_verify = false, no_transport = false;
  app.add_option("orders", files, "order files (FORMATS.md pallet order JSON)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  // A number option, its default shown in --help.
  auto number = [&app](const char* names, auto& value, const char* help) {
    app.add_option(names, value, help)->capture_default_str();
  };
  number("--k-max", b.k_max, "largest k of the sweep");
  number("--k-step", b.k_step, "step of the sweep");
  number("--k-fixed,--k", b.k_fixed, "run only this k (no sweep)");
  number("--resolution,--resolution-mm", b.resolution_mm, "grid cell size, mm");
  number("--height-tolerance,--height-tolerance-mm", b.height_tolerance_mm,
         "heights within this count as one level, mm");
  number("--threads", b.threads, "sweep threads (0 = all cores)");
  number("--com-margin", b.com_margin_fraction,
         "statics margin past the centre of mass, fraction of a side");
  number("--w-base-supports", b.w_base_supports, "weight of the base-supports criterion");
  number("--w-sides-supported,--w-sides", b.w_sides_supported,
         "weight of the sides-supported criterion");
  number("--w-surface-support,--w-surface", b.w_surface_support,
         "weight of the surface-support criterion");
  number("--w-base-height", b.w_base_height, "weight of the base-height criterion");
  number("--w-volume", b.w_volume, "weight of the volume criterion");
  number("--base-support-min-fraction", b.base_support_min_fraction,
         "share of the base a box below must carry to count as a support");
  number("--min-base-support", b.min_base_support_fraction, "minimum supported share of a base");
  number("--w-density", b.w_density, "weight of stack density in the global score");
  number("--support-divisor", b.support_divisor, "divisor of avg box support in the global score");
  const std::map<std::string, DensityBounds> kBounds = {{"stack", DensityBounds::kStack},
                                                        {"pallet", DensityBounds::kPallet}};
  app.add_option("--density-bounds", b.density_bounds,
                 "what the global score's density is measured against: stack (default) or pallet")
      ->transform(CLI::CheckedTransformer(kBounds, CLI::ignore_case));
  const std::map<std::string, LocalCandidates> kCandidates = {
      {"per-state", LocalCandidates::kPerState}, {"per-map", LocalCandidates::kPerMap}};
  app.add_option("--local-candidates", b.local_candidates,
                 "children of a state: the k_local best drops of all maps (per-state, default) "
                 "or k_local per map (per-map)")
      ->transform(CLI::CheckedTransformer(kCandidates, CLI::ignore_case));
  const std::map<std::string, SweepChoice> kChoices = {{"score", SweepChoice::kGlobalScore},
                                                       {"volume", SweepChoice::kVolume}};
  app.add_option("--sweep-choice", b.sweep_choice,
                 "run of the k sweep returned: score (best GlobalScore, default) or volume")
      ->transform(CLI::CheckedTransformer(kChoices, CLI::ignore_case));
  app.add_option("--robot", robot, "one-sided, multi-sided or top-front (any case, - or _)")
      ->capture_default_str();
  app.add_flag("--robot-constraint", options.robot_constraint,
               "robot-packability as a hard constraint on drops");
  app.add_flag("--no-verify", no_verify, "skip the physics replay");
  app.add_flag("--no-transport-test,--no-transport", no_transport,
               "skip the transport test of the replay");
  bool no_replan = false;
  app.add_flag("--no-replan-unstable", no_replan,
               "return an UNSTABLE plan as it is (no re-plan with stricter statics)");
  CLI11_PARSE(app, argc, argv);
  absl::StatusOr<RobotModel> model = sequence::ParseRobotModel(robot);
  if (!model.ok()) {
    std::cerr << model.status() << "\n";
    return 2;
  }
  options.robot = *model;
  options.verify = !no_verify;
  options.replay.transport_test = !no_transport;
  if (no_replan) options.unstable_retries.clear();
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
