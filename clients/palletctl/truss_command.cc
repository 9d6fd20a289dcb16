// palletctl truss JOB.json [-o PLAN.json] [--skip-replay] [--web-order ...]
// [--buffer-capacity N]: sends a truss job (a saw file: FORMATS.md truss job,
// the canonical JSON of palletplan.v1.PlanTrussRequest) to PlanTruss, writes
// the returned plan (a palletplan.v1.TrussPlan file) and prints per bin the
// parts placed, the §4.2 metrics and the replay verdict.
// Exit: 0 every bin STABLE (or the replay skipped), 3 invalid job, 4 a bin
// not STABLE, 5 unreachable / deadline, 6 busy, 1 other. Parts left in the
// buffer or not placed are listed with their reason; they do not change the
// exit code (the placer reports them, it does not fail on them).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "clients/palletctl/common.h"
#include "clients/palletctl/render_flags.h"
#include "palletplan/v1/truss.grpc.pb.h"
#include "server/plan_files.h"

namespace palletplan::palletctl {
namespace {

namespace v1 = palletplan::v1;

constexpr double kDefaultDeadlineS = 120;

struct TrussArgs {
  std::string job_path;
  std::string plan_path;
  bool skip_replay = false;
  std::string web_order;  // "", STACK_FIRST, FLOOR_FIRST
  int buffer_capacity = -1;
  RenderFlags render;  // --render OUT
};

std::string Pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100 * f);
  return buf;
}

int RunTruss(const GlobalOptions& global, const TrussArgs& args) {
  v1::PlanTrussRequest request;
  if (absl::Status read = ReadJsonFile(args.job_path, &request); !read.ok()) {
    return ReportLocalError(global, "cannot read truss job", read, kInvalidInput);
  }
  if (args.skip_replay) request.mutable_options()->set_skip_replay(true);
  if (args.web_order == "STACK_FIRST") {
    request.mutable_options()->set_web_order(v1::WEB_STACK_FIRST);
  } else if (args.web_order == "FLOOR_FIRST") {
    request.mutable_options()->set_web_order(v1::WEB_FLOOR_FIRST);
  }
  if (args.buffer_capacity >= 0) {
    request.mutable_options()->set_buffer_capacity(args.buffer_capacity);
  }

  auto stub = v1::TrussService::NewStub(MakeChannel(global));
  grpc::ClientContext context;
  SetDeadline(context, global.DeadlineOr(kDefaultDeadlineS));
  v1::PlanTrussResponse response;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = stub->PlanTruss(&context, request, &response);
  const double call_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) return ReportRpcError(global, "PlanTruss", status);
  const v1::TrussPlan& plan = response.plan();

  if (!args.plan_path.empty()) {
    if (absl::Status written = WriteJsonFile(args.plan_path, plan); !written.ok()) {
      return ReportLocalError(global, "cannot write plan", written, kError);
    }
  }
  if (!args.render.path.empty()) {
    if (const int drawn = WriteTrussPicture(global, args.render, plan, &request); drawn != kOk) return drawn;
  }
  int in_bin = 0, in_buffer = 0, not_placed = 0;
  for (const v1::TrussPartPlacement& p : plan.parts()) {
    in_bin += p.status() == v1::IN_BIN;
    in_buffer += p.status() == v1::IN_BUFFER;
    not_placed += p.status() == v1::NOT_PLACED;
  }
  bool all_stable = true;
  for (const v1::TrussBin& b : plan.bins()) {
    all_stable &= b.verification().verdict() == v1::STABLE;
  }
  const ExitCode code =
      (all_stable || request.options().skip_replay()) ? kOk : kNotStable;

  if (global.json) {
    nlohmann::json out = {{"job_id", plan.job_id()},      {"parts", plan.parts_size()},
                          {"in_bin", in_bin},             {"in_buffer", in_buffer},
                          {"not_placed", not_placed},     {"call_s", call_s},
                          {"plan_file", args.plan_path},  {"exit_code", static_cast<int>(code)}};
    if (!args.render.path.empty()) out["picture_file"] = args.render.path;
    nlohmann::json bins = nlohmann::json::array();
    for (const v1::TrussBin& b : plan.bins()) {
      bins.push_back({{"truss_id", b.truss_id()},
                      {"parts", b.parts_size()},
                      {"complete", b.complete()},
                      {"verdict", v1::Verdict_Name(b.verification().verdict())}});
    }
    out["bins"] = bins;
    PrintJson(out);
    return code;
  }
  std::cout << "job:         " << (plan.job_id().empty() ? "(no id)" : plan.job_id()) << "\n";
  std::cout << "parts:       " << in_bin << " of " << plan.parts_size() << " in bins, "
            << in_buffer << " left in the buffer, " << not_placed << " not placed\n";
  for (const v1::TrussPartPlacement& p : plan.parts()) {
    if (p.status() != v1::IN_BIN) {
      std::cout << "  " << v1::TrussPartStatus_Name(p.status()) << " " << p.part_id() << ": "
                << p.reason() << "\n";
    }
  }
  for (const v1::TrussBin& b : plan.bins()) {
    std::cout << "bin " << b.bin() << " (slot " << b.slot() << ", truss " << b.truss_id()
              << "): " << b.parts_size() << " parts" << (b.complete() ? ", complete" : "")
              << ", " << v1::Verdict_Name(b.verification().verdict());
    if (!b.verification().reason().empty()) std::cout << " (" << b.verification().reason() << ")";
    std::cout << "\n";
    for (const auto& [name, m] : {std::pair<const char*, const v1::TrussSideMetrics*>{
                                      "left ", &b.left()},
                                  {"right", &b.right()}}) {
      std::cout << "  " << name << ": vol " << Pct(m->overall_volume_utilisation())
                << ", in-bin vol " << Pct(m->in_bin_volume_utilisation()) << ", in-bin density "
                << Pct(m->in_bin_packing_density()) << ", density "
                << Pct(m->overall_packing_density()) << "\n";
    }
  }
  std::cout << "buffer:      " << plan.buffer_events_size() << " events, at most "
            << plan.max_buffer_occupancy() << " parts at once\n";
  std::printf("time:        %.3f s (placement %.4f s)\n", call_s, plan.runtime_s());
  if (!args.render.path.empty()) std::cout << "picture:     " << args.render.path << "\n";
  return code;
}

}  // namespace

Command RegisterTrussCommand(CLI::App& root, const GlobalOptions& global) {
  auto args = std::make_shared<TrussArgs>();
  CLI::App* sub = root.add_subcommand(
      "truss",
      "Sort the parts of a truss job (saw file, FORMATS.md) into bins with palletd's truss "
      "placer (Azam) and replay every bin. Exit 0 when every bin is STABLE.");
  sub->add_option("job", args->job_path, "truss job file (JSON)")->required();
  sub->add_option("-o,--output", args->plan_path, "write the truss plan to this file");
  sub->add_flag("--skip-replay", args->skip_replay, "no physics replay of the bins");
  sub->add_option("--web-order", args->web_order, "STACK_FIRST (thesis, default) or FLOOR_FIRST")
      ->check(CLI::IsMember({"STACK_FIRST", "FLOOR_FIRST"}));
  sub->add_option("--buffer-capacity", args->buffer_capacity,
                  "buffer bin size in parts (0 = unlimited)")
      ->check(NonNegative());
  args->render.AddPathTo(sub, "--render", "also draw every bin: OUT.svg, OUT.png or OUT.html");
  return {sub, [&global, args] { return RunTruss(global, *args); }};
}

}  // namespace palletplan::palletctl
