// palletctl verify PLAN.json --order ORDER.json [replay flags]: sends a plan
// from any planner (only pallet and placements are needed) with its order to
// VerifyPlan and prints the physics report and the order's rules the plan
// breaks (VerifyPlanResponse.violations).
// Exit: 0 STABLE and no violation, 3 invalid plan or order, 4 UNSTABLE / not
// run / a violation, 5 unreachable / deadline, 6 busy, 1 other.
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

constexpr double kDefaultDeadlineS = 300;

struct VerifyArgs : FileArgs {
  std::string order_path;
  PlanFlags flags;
  RenderFlags render;  // --render OUT
};

constexpr FileCommandText kText = {
    "verify",
    "Replay PLAN.json (from any planner; pallet and placements are enough) against its order "
    "in palletd's physics and print the verdict. Exit 0 when STABLE.",
    "plan", "plan file (JSON)", "write the plan with this verification to this file"};


int RunVerify(const GlobalOptions& global, const VerifyArgs& args) {
  v1::VerifyPlanRequest request;
  if (const int read = ReadAnyPlanFile(global, args.input, request.mutable_plan()); read != kOk) {
    return read;
  }
  absl::StatusOr<v1::PlanPalletRequest> order = ReadPlanRequestFile(args.order_path);
  if (!order.ok()) {
    return ReportLocalError(global, "cannot read order", order.status(), kInvalidInput);
  }
  // Replay options: the order file's, then the flags on top.
  if (order->options().has_replay()) *request.mutable_replay() = order->options().replay();
  args.flags.ApplyReplayTo(request.mutable_replay());
  *request.mutable_order() = *std::move(order);

  const auto called = CallPalletd(global, "VerifyPlan", kDefaultDeadlineS,
                                  &v1::PalletService::Stub::VerifyPlan, request);
  if (called.rc != kOk) return called.rc;
  const v1::VerifyPlanResponse& response = called.response;
  const double call_s = called.seconds;

  // The plan as given, with this report as its verification.
  v1::Plan verified = request.plan();
  *verified.mutable_verification() = response.verification();
  if (const int rc = WriteOutputFile(global, args.output, verified); rc != kOk) return rc;
  if (const int rc = WritePlanPicture(global, args.render, {verified}, &request.order());
      rc != kOk)
    return rc;
  ExitCode code = ExitCodeForVerification(response.verification());
  if (response.violations_size() > 0) code = kNotStable;
  if (global.json) {
    nlohmann::json out = VerificationSummaryJson(response.verification(), call_s);
    out["violations"] = nlohmann::json(std::vector<std::string>(response.violations().begin(),
                                                               response.violations().end()));
    out["plan_file"] = args.input;
    if (!args.render.path.empty()) out["picture_file"] = args.render.path;
    out["exit_code"] = static_cast<int>(code);
    PrintJson(out);
  } else {
    PrintVerificationSummary(std::cout, response.verification(), request.plan(), call_s);
    for (const std::string& v : response.violations()) std::cout << "violates order: " << v << "\n";
    if (!args.render.path.empty()) std::cout << "picture:        " << args.render.path << "\n";
  }
  return code;
}

}  // namespace

Command RegisterVerifyCommand(CLI::App& root, const GlobalOptions& global) {
  auto [sub, args] = FileCommand<VerifyArgs>(root, kText);
  sub->add_option("--order", args->order_path, "the order the plan was made for (masses, limits)")
      ->required();
  args->flags.AddReplayTo(sub);
  args->render.AddPathTo(sub, "--render",
                         "also draw the plan with this replay: OUT.svg, OUT.png or OUT.html");
  return Bind(sub, global, args, RunVerify);
}

}  // namespace palletplan::palletctl
