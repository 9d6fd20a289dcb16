// palletctl's human summary of a verification.
#include "clients/palletctl/summary.h"

#include <sstream>

#include <gtest/gtest.h>

namespace palletplan::palletctl {
namespace {

v1::Verification StableWithTransport() {
  v1::Verification v;
  v.set_verdict(v1::STABLE);
  for (const char* d : {"+x", "-x", "+y", "-y"}) {
    v1::TransportResult* t = v.add_transport();
    t->set_direction(d);
    t->set_held_g(0.25);
  }
  return v;
}

TEST(SummaryTest, TransportLineSaysWhenAStopCutTheTestShort) {
  v1::Verification v = StableWithTransport();
  v.set_stopped(v1::STOP_DEADLINE);
  std::ostringstream out;
  PrintVerificationSummary(out, v, v1::Plan{}, 1.0);
  EXPECT_NE(out.str().find("transport held: +x 0.25 g -x 0.25 g +y 0.25 g -y 0.25 g (cut short: "
                           "deadline / time limit)\n"),
            std::string::npos)
      << out.str();
}

TEST(SummaryTest, TransportLineOfAFinishedTestHasNoNote) {
  std::ostringstream out;
  PrintVerificationSummary(out, StableWithTransport(), v1::Plan{}, 1.0);
  EXPECT_NE(out.str().find("-y 0.25 g\n"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("cut short"), std::string::npos) << out.str();
}

// BoxMotion indices count placements in seq order; the plan file may list
// them in another.
TEST(SummaryTest, FirstMoverIsNamedBySeqOrder) {
  v1::Plan plan;
  for (auto [seq, sku] : {std::pair{2, "B"}, std::pair{1, "A"}}) {
    v1::Placement* p = plan.add_placements();
    p->set_seq(seq);
    p->set_sku(sku);
  }
  v1::Verification v;
  v.set_verdict(v1::UNSTABLE);
  v.set_first_moved_index(1);  // the second put down: seq 2, B
  std::ostringstream out;
  PrintVerificationSummary(out, v, plan, 1.0);
  EXPECT_NE(out.str().find("first mover:    box 1 (seq 2, sku B)"), std::string::npos)
      << out.str();
}

TEST(SummaryTest, NotRunIsOkOnlyWhenVerificationWasOff) {
  v1::Plan plan;
  plan.mutable_verification()->set_verdict(v1::NOT_RUN);
  plan.mutable_verification()->set_not_requested(true);
  EXPECT_EQ(ExitCodeForPlan(plan), kOk);
  // A palletd from before not_requested: NOT_RUN without a stop is the same.
  plan.mutable_verification()->set_not_requested(false);
  EXPECT_EQ(ExitCodeForPlan(plan), kOk);
  // A stop (time limit, deadline) left the plan unverified.
  plan.mutable_verification()->set_stopped(v1::STOP_DEADLINE);
  EXPECT_EQ(ExitCodeForPlan(plan), kNotStable);
  plan.mutable_verification()->set_verdict(v1::UNSTABLE);
  plan.mutable_verification()->set_stopped(v1::STOP_NONE);
  EXPECT_EQ(ExitCodeForPlan(plan), kNotStable);
}

TEST(SummaryTest, AnUnpackablePlanGivesTheSequencersNoteOnItsOwnLine) {
  v1::Plan plan;
  plan.set_robot_model(v1::ROBOT_ONE_SIDED);
  plan.set_robot_packable(false);
  plan.set_sequence_note("not robot-packable (ONE_SIDED): 2 boxes block each other");
  std::ostringstream out;
  PrintPlanSummary(out, plan, 1.0);
  EXPECT_NE(out.str().find("robot: NOT robot-packable\n  why:          not robot-packable "
                           "(ONE_SIDED): 2 boxes block each other\n"),
            std::string::npos)
      << out.str();
}

}  // namespace
}  // namespace palletplan::palletctl
