#include "app/pipeline.h"

namespace palletplan {
namespace {

using P = PipelineOptions;

OptionTable<P> MakeTable() {
  // replan_unstable is whether the safety net's retries are on.
  OptionSpec<P> replan{"replan_unstable", "replan-unstable", OptionKind::kBool,
                       [](const P& p) { return p.unstable_retries.empty() ? 0.0 : 1.0; },
                       [](P& p, double v) {
                         if (v == 0) p.unstable_retries.clear();
                         else if (p.unstable_retries.empty()) p.unstable_retries = P{}.unstable_retries;
                       }};
  replan.help = "re-plan with stricter statics when the replay says UNSTABLE";
  return {
      Opt<&P::time_limit_s>("time_limit_s", "time-limit",
                            "wall-clock limit of the call's work; planning then returns its best "
                            "plan so far (0 = none)")
          .Range(0, 86400).Unit("s").ZeroIsDefault(),
      Opt<&P::verify>("verify", "verify", "run the physics replay before answering"),
      replan,
      Opt<&P::robot>("robot_model", "robot", "robot model of the loading sequence")
          .Choices({{"one-sided", "ROBOT_ONE_SIDED", static_cast<int>(RobotModel::kOneSided),
                     "top, front and right of the box free (Theorem 1)"},
                    {"multi-sided", "ROBOT_MULTI_SIDED", static_cast<int>(RobotModel::kMultiSided),
                     "top and two adjacent sides free (Theorem 2)"},
                    {"top-front", "ROBOT_TOP_FRONT", static_cast<int>(RobotModel::kTopFront),
                     "top and front only (H_Y, §4)"}}),
      Opt<&P::robot_constraint>("robot_constraint", "robot-constraint",
                                "robot-packability for robot_model as a hard constraint: every "
                                "plan has a loading order that robot can build"),
  };
}

}  // namespace

const OptionTable<PipelineOptions>& PipelineOptionTable() {
  static const OptionTable<PipelineOptions>* table = new OptionTable<PipelineOptions>(MakeTable());
  return *table;
}

}  // namespace palletplan
