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
#include "server/plan_files.h"

namespace palletplan::palletctl {
namespace {

namespace v1 = palletplan::v1;

constexpr double kDefaultDeadlineS = 300;

struct VerifyArgs {
  std::string plan_path;
  std::string order_path;
  std::string report_path;
  PlanFlags flags;
  RenderFlags render;  // --render OUT
};

int RunVerify(const GlobalOptions& global, const VerifyArgs& args) {
  v1::VerifyPlanRequest request;
  if (const int read = ReadAnyPlanFile(global, args.plan_path, request.mutable_plan()); read != kOk) {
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

  auto stub = v1::PalletService::NewStub(MakeChannel(global));
  grpc::ClientContext context;
  SetDeadline(context, global.DeadlineOr(kDefaultDeadlineS));
  v1::VerifyPlanResponse response;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = stub->VerifyPlan(&context, request, &response);
  const double call_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) return ReportRpcError(global, "VerifyPlan", status);

  // The plan as given, with this report as its verification.
  v1::Plan verified = request.plan();
  *verified.mutable_verification() = response.verification();
  if (!args.report_path.empty()) {
    if (absl::Status written = WriteJsonFile(args.report_path, verified); !written.ok()) {
      return ReportLocalError(global, "cannot write plan", written, kError);
    }
  }
  if (!args.render.path.empty()) {
    const int drawn = WritePlanPicture(global, args.render, {verified}, &request.order());
    if (drawn != kOk) return drawn;
  }
  ExitCode code = ExitCodeForVerification(response.verification());
  if (response.violations_size() > 0) code = kNotStable;
  if (global.json) {
    nlohmann::json out = VerificationSummaryJson(response.verification(), call_s);
    out["violations"] = nlohmann::json(std::vector<std::string>(response.violations().begin(),
                                                               response.violations().end()));
    out["plan_file"] = args.plan_path;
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
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = root.add_subcommand(
      "verify",
      "Replay PLAN.json (from any planner; pallet and placements are enough) against "
      "its order in palletd's physics and print the verdict. Exit 0 when STABLE.");
  sub->add_option("plan", args->plan_path, "plan file (JSON)")->required();
  sub->add_option("--order", args->order_path,
                  "the order the plan was made for (masses, limits)")
      ->required();
  sub->add_option("-o,--output", args->report_path,
                  "write the plan with this verification to this file");
  args->flags.AddReplayTo(sub);
  args->render.AddPathTo(sub, "--render", "also draw the plan with this replay: OUT.svg, OUT.png or OUT.html");
  return {sub, [&global, args] { return RunVerify(global, *args); }};
}

}  // namespace palletplan::palletctl
