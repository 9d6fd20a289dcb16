// palletctl's planner flags land in PlanOptions; flags not given leave it alone.
#include "clients/palletctl/plan_flags.h"

#include <gtest/gtest.h>

namespace palletplan::palletctl {
namespace {

v1::PlanOptions Parse(std::vector<std::string> args) {
  CLI::App app;
  PlanFlags flags;
  flags.AddTo(&app);
  args.insert(args.begin(), "palletctl");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  v1::PlanOptions options;
  flags.ApplyTo(&options);
  return options;
}

TEST(PlanFlagsTest, ChoiceFlagsSetTheirEnumField) {
  const v1::PlanOptions o =
      Parse({"--robot", "top-front", "--density-bounds", "pallet", "--local-candidates",
             "per-map", "--sweep-choice", "volume"});
  EXPECT_EQ(o.robot_model(), v1::ROBOT_TOP_FRONT);
  EXPECT_EQ(o.density_bounds(), v1::DENSITY_BOUNDS_PALLET);
  EXPECT_EQ(o.local_candidates(), v1::LOCAL_CANDIDATES_PER_MAP);
  EXPECT_EQ(o.sweep_choice(), v1::SWEEP_CHOICE_VOLUME);
  const v1::PlanOptions d = Parse({"--density-bounds", "stack", "--sweep-choice", "score"});
  EXPECT_EQ(d.density_bounds(), v1::DENSITY_BOUNDS_STACK);
  EXPECT_EQ(d.sweep_choice(), v1::SWEEP_CHOICE_GLOBAL_SCORE);
}

// The README and `palletctl sequence` spell the robot models as the enum
// does; `plan` takes either spelling.
TEST(PlanFlagsTest, ChoiceNamesTakeAnyCaseAndUnderscores) {
  EXPECT_EQ(Parse({"--robot", "MULTI_SIDED"}).robot_model(), v1::ROBOT_MULTI_SIDED);
  EXPECT_EQ(Parse({"--robot", "Top_Front"}).robot_model(), v1::ROBOT_TOP_FRONT);
  EXPECT_EQ(Parse({"--local-candidates", "PER_MAP"}).local_candidates(),
            v1::LOCAL_CANDIDATES_PER_MAP);
}

TEST(PlanFlagsTest, ChoiceFlagsNotGivenLeaveTheFieldsUnset) {
  const v1::PlanOptions o = Parse({});
  EXPECT_EQ(o.robot_model(), v1::ROBOT_MODEL_UNSPECIFIED);
  EXPECT_EQ(o.density_bounds(), v1::DENSITY_BOUNDS_UNSPECIFIED);
  EXPECT_EQ(o.local_candidates(), v1::LOCAL_CANDIDATES_UNSPECIFIED);
  EXPECT_EQ(o.sweep_choice(), v1::SWEEP_CHOICE_UNSPECIFIED);
}

TEST(PlanFlagsTest, AnUnknownChoiceIsAUsageError) {
  EXPECT_THROW(Parse({"--sweep-choice", "luck"}), CLI::ValidationError);
}

}  // namespace
}  // namespace palletplan::palletctl
