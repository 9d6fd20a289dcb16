// palletctl plan ORDER.json [-o PLAN.json] [planner flags]: sends the order
// (a PlanPalletRequest file; flags override its options) to PlanPallet,
// writes the returned plan (a palletplan.v1.Plan file) and prints a summary.
// Exit: 0 stable plan (or verification switched off), 3 invalid order,
// 4 plan not stable, 5 unreachable / deadline, 6 busy, 1 other.
#include <chrono>
#include <iostream>
#include <memory>

#include "clients/palletctl/common.h"
#include "clients/palletctl/plan_flags.h"
#include "clients/palletctl/render_flags.h"
#include "clients/palletctl/summary.h"
#include "palletplan/v1/pallet.grpc.pb.h"
#include "api/plan_files.h"

namespace palletplan::palletctl {
namespace {

constexpr double kDefaultDeadlineS = 600;

struct PlanArgs : FileArgs {
  PlanFlags flags;
  RenderFlags render;  // --render OUT
};

constexpr FileCommandText kText = {
    "plan",
    "Plan a pallet: send ORDER.json (a PlanPalletRequest: order_id, pallet, items, options) to "
    "PlanPallet, write the plan to -o, print a summary. Exit 0 when the plan is STABLE.",
    "order", "order file (JSON)",
    "plan file to write (a palletplan.v1.Plan in JSON); none = not written"};


int RunPlan(const GlobalOptions& global, const PlanArgs& args) {
  absl::StatusOr<v1::PlanPalletRequest> request = ReadPlanRequestFile(args.input);
  if (!request.ok()) {
    return ReportLocalError(global, "cannot read order", request.status(), kInvalidInput);
  }
  args.flags.ApplyTo(request->mutable_options());

  const auto called = CallPalletd(global, "PlanPallet", kDefaultDeadlineS,
                                  &v1::PalletService::Stub::PlanPallet, *request);
  if (called.rc != kOk) return called.rc;
  const v1::PlanPalletResponse& response = called.response;
  const double call_s = called.seconds;

  if (const int rc = WriteOutputFile(global, args.output, response.plan()); rc != kOk) return rc;
  if (const int rc = WritePlanPicture(global, args.render, {response.plan()}, &*request);
      rc != kOk)
    return rc;
  const ExitCode code = ExitCodeForPlan(response.plan());
  if (global.json) {
    nlohmann::json out = PlanSummaryJson(response.plan(), call_s);
    out["plan_file"] = args.output;
    if (!args.render.path.empty()) out["picture_file"] = args.render.path;
    out["exit_code"] = static_cast<int>(code);
    PrintJson(out);
  } else {
    PrintPlanSummary(std::cout, response.plan(), call_s);
    if (!args.output.empty()) std::cout << "plan file:      " << args.output << "\n";
    if (!args.render.path.empty()) std::cout << "picture:        " << args.render.path << "\n";
  }
  return code;
}

}  // namespace

Command RegisterPlanCommand(CLI::App& root, const GlobalOptions& global) {
  auto [sub, args] = FileCommand<PlanArgs>(root, kText);
  args->flags.AddTo(sub);
  args->render.AddPathTo(sub, "--render", "also draw the plan: OUT.svg, OUT.png or OUT.html");
  return Bind(sub, global, args, RunPlan);
}

}  // namespace palletplan::palletctl
