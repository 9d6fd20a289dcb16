// physics/truss_replay: the open bin's scene, statics against the replay
// (a part overhanging an open end by less than half stays, by more it tips),
// and the saw files' bins STABLE.
#include "gtest/gtest.h"
#include "physics/truss_replay.h"
#include "planner/truss/truss_json.h"
#include "planner/truss/truss_placer.h"
#include "tests/planner/truss/truss_test_util.h"

namespace palletplan::truss {
namespace {

using testing::Build;
using testing::Find;
using testing::P;
using testing::Raw;

// A plan with one part on the bin floor at x, by hand (not from the placer).
TrussPlan OnePart(const TrussJob& job, int64_t x) {
  TrussPlan plan;
  plan.job_id = job.job_id;
  plan.bin_length_mm = job.bin_length_mm;
  plan.bin_width_mm = job.bin_width_mm;
  PartPlacement p;
  p.part_id = job.parts[0].part_id;
  p.status = PartStatus::kInBin;
  p.bin = 0;
  p.seq = 1;
  p.box = Box{x, 511, 0, job.parts[0].length_mm, 89, 38};
  plan.parts.push_back(p);
  TrussBin bin;
  bin.truss_id = "T1";
  bin.parts = {0};
  plan.bins.push_back(bin);
  return plan;
}

TEST(TrussReplayTest, SceneIsAnOpenBin) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T1", "LCB1", 2400)}));
  TrussPlan plan = PlanTruss(job);
  physics::Scene scene = physics::TrussBinScene(job, plan, 0);
  ASSERT_EQ(scene.statics.size(), 3u);  // floor + two side walls, no end walls
  EXPECT_EQ(scene.statics[0], (Box{0, 0, -20, 3000, 600, 20}));
  EXPECT_EQ(scene.statics[1], (Box{0, -20, -20, 3000, 20, 170}));
  EXPECT_EQ(scene.statics[2], (Box{0, 600, -20, 3000, 20, 170}));
  ASSERT_EQ(scene.bodies.size(), 2u);
  EXPECT_EQ(scene.bodies[0].id, "T1-LCT1");  // placement order
  EXPECT_EQ(scene.bodies[1].box, Find(plan, "T1-LCB1").box);
  EXPECT_NEAR(scene.bodies[0].mass_kg, 2000 * 89 * 38 * 450e-9, 1e-3);
}

TEST(TrussReplayTest, OverhangPastTheOpenEndAgainstStatics) {
  // A 1200 mm part on the floor, its far end over the open end x = 3000.
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LWM1", 1200)}));
  // 1/3 out (the 2/3 rule): centre of mass 200 mm inside: stays.
  TrussPlan keep = OnePart(job, 3000 - 800);
  ASSERT_TRUE(physics::VerifyTrussPlan(job, &keep).ok());
  EXPECT_EQ(keep.bins[0].verification.verdict, Verdict::kStable);
  EXPECT_LT(keep.bins[0].verification.max_displacement_mm, 2.0);
  // 60 % out: centre of mass 120 mm past the edge: tips off.
  TrussPlan tip = OnePart(job, 3000 - 480);
  ASSERT_TRUE(physics::VerifyTrussPlan(job, &tip).ok());
  EXPECT_EQ(tip.bins[0].verification.verdict, Verdict::kUnstable);
  EXPECT_EQ(tip.bins[0].verification.first_moved_part, "T1-LWM1");
}

TEST(TrussReplayTest, BadSceneIsAnError) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LWM1", 1200)}));
  TrussPlan floating = OnePart(job, 2000);
  floating.parts[0].box.z = 300;
  absl::Status s = physics::VerifyTrussPlan(job, &floating);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("bin 0 (truss T1)"), std::string::npos) << s;
  EXPECT_EQ(floating.bins[0].verification.verdict, Verdict::kNotRun);
}

// The scene's envelope follows the job's rules: with 40 % inside allowed, a
// part may overhang by 60 % of its length, more than the 2/3 rule's half bin.
TEST(TrussReplayTest, TheEnvelopeFollowsTheJobsInsideFraction) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LWM1", 4000)}));
  job.params.min_inside_fraction = 0.4;
  TrussPlan plan = OnePart(job, 3000 - 1600);  // 1600 mm inside, 2400 mm out
  const absl::Status s = physics::VerifyTrussPlan(job, &plan);
  EXPECT_TRUE(s.ok()) << s;
  EXPECT_NE(plan.bins[0].verification.verdict, Verdict::kNotRun);
  const physics::Scene scene = physics::TrussBinScene(job, plan, 0);
  EXPECT_LE(scene.envelope.x, -4500);  // (1 - 0.4) / 0.4 of the bin's length
  EXPECT_GE(scene.envelope.max_x(), 3000 + 4500);
}

class SawReplayTest : public ::testing::TestWithParam<const char*> {};

TEST_P(SawReplayTest, EveryBinStable) {
  auto raw = ReadTrussJobFile(std::string(PALLETPLAN_TEST_DATA) + "/truss/" + GetParam());
  ASSERT_TRUE(raw.ok()) << raw.status();
  auto job = BuildTrussJob(*raw);
  ASSERT_TRUE(job.ok()) << job.status();
  TrussPlan plan = PlanTruss(*job);
  ASSERT_TRUE(physics::VerifyTrussPlan(*job, &plan).ok());
  for (const TrussBin& b : plan.bins) {
    EXPECT_EQ(b.verification.verdict, Verdict::kStable)
        << b.truss_id << ": " << b.verification.reason << " first moved "
        << b.verification.first_moved_part;
    EXPECT_LT(b.verification.max_displacement_mm, 10.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Saw, SawReplayTest,
                         ::testing::Values("saw-01.json", "saw-02.json", "saw-03.json",
                                           "saw-04.json", "saw-05.json", "saw-06.json"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.')).replace(3, 1, "_");
                         });

}  // namespace
}  // namespace palletplan::truss
