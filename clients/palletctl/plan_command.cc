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
#include "server/plan_files.h"

namespace palletplan::palletctl {
namespace {

namespace v1 = palletplan::v1;

constexpr double kDefaultDeadlineS = 600;

struct PlanArgs {
  std::string order_path;
  std::string plan_path;
  PlanFlags flags;
  RenderFlags render;  // --render OUT
};

int RunPlan(const GlobalOptions& global, const PlanArgs& args) {
  absl::StatusOr<v1::PlanPalletRequest> request = ReadPlanRequestFile(args.order_path);
  if (!request.ok()) {
    return ReportLocalError(global, "cannot read order", request.status(), kInvalidInput);
  }
  args.flags.ApplyTo(request->mutable_options());

  auto stub = v1::PalletService::NewStub(MakeChannel(global));
  grpc::ClientContext context;
  SetDeadline(context, global.DeadlineOr(kDefaultDeadlineS));
  v1::PlanPalletResponse response;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = stub->PlanPallet(&context, *request, &response);
  const double call_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) return ReportRpcError(global, "PlanPallet", status);

  if (!args.plan_path.empty()) {
    if (absl::Status written = WriteJsonFile(args.plan_path, response.plan()); !written.ok()) {
      return ReportLocalError(global, "cannot write plan", written, kError);
    }
  }
  if (!args.render.path.empty()) {
    const int drawn = WritePlanPicture(global, args.render, {response.plan()}, &*request);
    if (drawn != kOk) return drawn;
  }
  const ExitCode code = ExitCodeForPlan(response.plan());
  if (global.json) {
    nlohmann::json out = PlanSummaryJson(response.plan(), call_s);
    out["plan_file"] = args.plan_path;
    if (!args.render.path.empty()) out["picture_file"] = args.render.path;
    out["exit_code"] = static_cast<int>(code);
    PrintJson(out);
  } else {
    PrintPlanSummary(std::cout, response.plan(), call_s);
    if (!args.plan_path.empty()) std::cout << "plan file:      " << args.plan_path << "\n";
    if (!args.render.path.empty()) std::cout << "picture:        " << args.render.path << "\n";
  }
  return code;
}

}  // namespace

Command RegisterPlanCommand(CLI::App& root, const GlobalOptions& global) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = root.add_subcommand(
      "plan",
      "Plan a pallet: send ORDER.json (a PlanPalletRequest: order_id, pallet, items, "
      "options) to PlanPallet, write the plan to -o, print a summary. Exit 0 when the "
      "plan is STABLE.");
  sub->add_option("order", args->order_path, "order file (JSON)")->required();
  sub->add_option("-o,--output", args->plan_path,
                  "plan file to write (a palletplan.v1.Plan in JSON); none = not written");
  args->flags.AddTo(sub);
  args->render.AddPathTo(sub, "--render", "also draw the plan: OUT.svg, OUT.png or OUT.html");
  return {sub, [&global, args] { return RunPlan(global, *args); }};
}

}  // namespace palletplan::palletctl
