// Each placement rule of Azam §3.3 / §3.5 on hand-made cases with positions
// worked out by hand, plus the §4.2 metrics. Bin 3000 x 600 unless said:
// halves y in [300, 600] (left) and [0, 300] (right); gap 15; 2/3 inside.
#include "gtest/gtest.h"
#include "planner/truss/truss_placer.h"
#include "tests/planner/truss/truss_checker.h"
#include "tests/planner/truss/truss_test_util.h"

namespace palletplan::truss {
namespace {

using testing::Build;
using testing::CheckTrussPlan;
using testing::Find;
using testing::P;
using testing::Raw;

TrussPlan PlanChecked(const TrussJob& job) {
  TrussPlan plan = PlanTruss(job);
  for (const std::string& e : CheckTrussPlan(job, plan)) ADD_FAILURE() << e;
  return plan;
}

TEST(TrussPlacerTest, ChordsAtTheOuterEdgeCentredAndStacked) {
  TrussJob job = Build(Raw(3000, 600,
                           {P("T1", "LCT1", 2000), P("T1", "RCT1", 2000), P("T1", "LCB1", 2400)}));
  TrussPlan plan = PlanChecked(job);
  const PartPlacement& lct = Find(plan, "T1-LCT1");
  ASSERT_EQ(lct.status, PartStatus::kInBin);
  EXPECT_EQ(lct.box, (Box{500, 511, 0, 2000, 89, 38}));  // x centred, y at the left edge
  const PartPlacement& rct = Find(plan, "T1-RCT1");
  EXPECT_EQ(rct.box, (Box{500, 0, 0, 2000, 89, 38}));    // right edge y = 0
  const PartPlacement& lcb = Find(plan, "T1-LCB1");
  EXPECT_EQ(lcb.box, (Box{300, 511, 38, 2400, 89, 38}));  // stacked on LCT1
  EXPECT_EQ(lcb.layer, 2);
  // c = 1500, support [500, 2500]: (1000 * 500) / (2400^2 / 8) per quadrant.
  EXPECT_NEAR(lcb.stability_x, 500000.0 / 720000.0, 1e-9);
  EXPECT_EQ(lct.seq, 1);
  EXPECT_EQ(rct.seq, 2);
  EXPECT_EQ(lcb.seq, 3);
  ASSERT_EQ(plan.bins.size(), 1u);
  EXPECT_TRUE(plan.bins[0].complete);
}

TEST(TrussPlacerTest, WebsBesideTheChordsAtTheTopCorner) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T1", "LWM1", 900),
                                       P("T1", "RCT1", 2000), P("T1", "RWS1", 900)}));
  TrussPlan plan = PlanChecked(job);
  // Top anchor: 2/3 of 900 = 600 inside, x = 3000 - 600; beside the 89 chord
  // with the 15 mm gap: left y = 600 - 89 - 15 - 89, right y = 89 + 15.
  EXPECT_EQ(Find(plan, "T1-LWM1").box, (Box{2400, 407, 0, 900, 89, 38}));
  EXPECT_EQ(Find(plan, "T1-RWS1").box, (Box{2400, 104, 0, 900, 89, 38}));
}

TEST(TrussPlacerTest, WebBeforeAnyChordKeepsTheChordLane) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LWM1", 900), P("T1", "LCT1", 2000, 140)}));
  TrussPlan plan = PlanChecked(job);
  // Reserved lane 140: y = 600 - 140 - 15 - 89 = 356; the 2x6 chord still
  // gets its edge: y = 600 - 140.
  EXPECT_EQ(Find(plan, "T1-LWM1").box, (Box{2400, 356, 0, 900, 89, 38}));
  EXPECT_EQ(Find(plan, "T1-LCT1").box, (Box{500, 460, 0, 2000, 140, 38}));
}

// A web that fits the half bin but not beside its chord lane can never be
// placed: NOT_PLACED at once, not kept in the buffer for good (where it
// would hold its truss's bin open).
TEST(TrussPlacerTest, AWebWiderThanTheHalfLessTheChordLaneIsNotPlaced) {
  // Half bin 300 mm; left chord 140 mm wide: a left web wider than 160 mm
  // never fits (one of 140 mm does, with the 15 mm gap).
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000, 140), P("T1", "LWM1", 900, 170),
                                       P("T1", "LWM2", 900, 140)}));
  TrussPlan plan = PlanChecked(job);
  const PartPlacement& wide = Find(plan, "T1-LWM1");
  EXPECT_EQ(wide.status, PartStatus::kNotPlaced);
  EXPECT_NE(wide.reason.find("less its chord lane (140 mm)"), std::string::npos) << wide.reason;
  EXPECT_EQ(Find(plan, "T1-LWM2").status, PartStatus::kInBin);
}

TEST(TrussPlacerTest, TwoThirdsRule) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LWM1", 3600), P("T1", "LCT1", 4500),
                                       P("T1", "RCT1", 4501), P("T1", "RWM1", 4600)}));
  TrussPlan plan = PlanChecked(job);
  // 3600 web: 2400 inside, 1200 overhang past the top end.
  EXPECT_EQ(Find(plan, "T1-LWM1").box.x, 600);
  // 4500 = 1.5 x 3000 is the longest that keeps 2/3 inside (centred chord).
  EXPECT_EQ(Find(plan, "T1-LCT1").status, PartStatus::kInBin);
  EXPECT_EQ(Find(plan, "T1-LCT1").box.x, -750);
  for (const char* id : {"T1-RCT1", "T1-RWM1"}) {
    const PartPlacement& p = Find(plan, id);
    EXPECT_EQ(p.status, PartStatus::kNotPlaced) << id;
    EXPECT_NE(p.reason.find("longer than bin length 3000 mm / min_inside_fraction"),
              std::string::npos)
        << p.reason;
  }
  // A looser rule (1/2 inside, no stability threshold: with half outside the
  // centroid sits on the bin's end) takes the 4600 web.
  TrussParams half;
  half.min_inside_fraction = 0.5;
  half.stability_threshold = 0;
  TrussJob loose = Build(Raw(3000, 600, {P("T1", "RWM1", 4600)}), half);
  TrussPlan plan2 = PlanChecked(loose);
  EXPECT_EQ(Find(plan2, "T1-RWM1").box.x, 3000 - 2300);
}

TEST(TrussPlacerTest, ThreeHighRule) {
  std::vector<RawTrussPart> parts;
  for (int i = 1; i <= 4; ++i) parts.push_back(P("T1", "LCT" + std::to_string(i), 2000));
  TrussPlan plan = PlanChecked(Build(Raw(3000, 600, parts)));
  EXPECT_EQ(Find(plan, "T1-LCT1").box.z, 0);
  EXPECT_EQ(Find(plan, "T1-LCT2").box.z, 38);
  EXPECT_EQ(Find(plan, "T1-LCT3").box.z, 76);
  EXPECT_EQ(Find(plan, "T1-LCT3").layer, 3);
  // The fourth goes beside, not on top: y = 511 - 15 - 89.
  EXPECT_EQ(Find(plan, "T1-LCT4").box, (Box{500, 407, 0, 2000, 89, 38}));

  TrussParams two;
  two.max_layers = 2;
  TrussPlan plan2 = PlanChecked(Build(Raw(3000, 600, parts), two));
  EXPECT_EQ(Find(plan2, "T1-LCT3").box, (Box{500, 407, 0, 2000, 89, 38}));
}

TEST(TrussPlacerTest, GapAlongTheBin) {
  // Floor-first order puts the second web on the floor, end to end with the
  // first, exactly `gap` before it.
  for (double gap : {15.0, 40.0}) {
    TrussParams params;
    params.web_order = WebOrder::kFloorFirst;
    params.gap_mm = gap;
    // Narrow bin: one web column per half (lane 140 + gap + 89 = half).
    const double width = 2 * (140 + gap + 89);
    TrussPlan plan = PlanChecked(
        Build(Raw(3000, width, {P("T1", "LWM1", 900), P("T1", "LWM2", 900)}), params));
    const Box a = Find(plan, "T1-LWM1").box, b = Find(plan, "T1-LWM2").box;
    EXPECT_EQ(a.x, 2400);
    EXPECT_EQ(b.z, 0);
    EXPECT_EQ(a.x - b.max_x(), static_cast<int64_t>(gap)) << "gap " << gap;
  }
}

TEST(TrussPlacerTest, StackFirstPutsTheNextWebOnThePrevious) {
  TrussPlan plan = PlanChecked(Build(Raw(3000, 600, {P("T1", "LWM1", 900), P("T1", "LWM2", 1200)})));
  const Box a = Find(plan, "T1-LWM1").box, b = Find(plan, "T1-LWM2").box;
  EXPECT_EQ(b.z, 38);
  EXPECT_EQ(b.x, 3000 - 800);  // its own top anchor
  EXPECT_EQ(b.y, a.y);
  // c = 2800; support [2400, 3300]: low 400 * 200, high 500 * 250, of 1200^2/8.
  EXPECT_NEAR(Find(plan, "T1-LWM2").stability_x, 80000.0 / 180000.0, 1e-9);
}

TEST(TrussPlacerTest, StabilityThresholdRefusesAPoorlySupportedSpot) {
  // A 600 web at the top corner, then a 2400 web: stacked at its top anchor
  // [1400, 3800] it would have no support below its centroid (2600): 0 %.
  TrussPlan plan = PlanChecked(Build(Raw(3000, 600, {P("T1", "LWM1", 600), P("T1", "LWM2", 2400)})));
  const PartPlacement& b = Find(plan, "T1-LWM2");
  EXPECT_EQ(b.box.z, 0);
  EXPECT_GE(b.stability_x, 0.10);
  // With the threshold at 0 the same spot is accepted.
  TrussParams zero;
  zero.stability_threshold = 0;
  TrussPlan plan0 = PlanTruss(Build(Raw(3000, 600, {P("T1", "LWM1", 600), P("T1", "LWM2", 2400)}), zero));
  EXPECT_EQ(Find(plan0, "T1-LWM2").box.z, 38);
}

TEST(TrussPlacerTest, BufferIsRetriedAfterEveryPlacement) {
  // One web column (narrow bin), floor first. P (3300) finds no spot next to
  // W1 (1500, [2000, 3500]) alone: stacked at its top anchor [800, 4100] the
  // support below its centroid 2450 is [2000, 2450]: 450 * 225 / (3300^2/8)
  // = 7.4 % < 10 %; on the floor it collides or keeps < 2/3 inside. Q (1900)
  // lands on the floor before W1, and P, retried, stacks on W1 + Q.
  TrussParams params;
  params.web_order = WebOrder::kFloorFirst;
  TrussJob job = Build(Raw(3000, 488, {P("T1", "LWM1", 1500), P("T1", "LWM2", 3300),
                                       P("T1", "LWM3", 1900)}),
                       params);
  TrussPlan plan = PlanChecked(job);
  const PartPlacement& w1 = Find(plan, "T1-LWM1");
  const PartPlacement& p = Find(plan, "T1-LWM2");
  const PartPlacement& q = Find(plan, "T1-LWM3");
  EXPECT_EQ(w1.box, (Box{2000, 244, 0, 1500, 89, 38}));
  EXPECT_EQ(q.box, (Box{85, 244, 0, 1900, 89, 38}));
  ASSERT_EQ(p.status, PartStatus::kInBin);
  EXPECT_EQ(p.box, (Box{800, 244, 38, 3300, 89, 38}));
  EXPECT_LT(q.seq, p.seq);
  ASSERT_EQ(plan.buffer_events.size(), 2u);
  EXPECT_EQ(plan.buffer_events[0].kind, BufferEvent::Kind::kEnter);
  EXPECT_EQ(plan.buffer_events[0].part_id, "T1-LWM2");
  EXPECT_EQ(plan.buffer_events[0].step, 1);
  EXPECT_NE(plan.buffer_events[0].reason.find("stability factor < 10 %"), std::string::npos)
      << plan.buffer_events[0].reason;
  EXPECT_EQ(plan.buffer_events[1].kind, BufferEvent::Kind::kLeave);
  EXPECT_EQ(plan.buffer_events[1].step, 2);
  EXPECT_EQ(plan.max_buffer_occupancy, 1);
}

TEST(TrussPlacerTest, NothingIsSlidUnderAPlacedPart) {
  // A 3600 web overhangs its 1500 support; a later short web must not be put
  // on the floor under the overhang (the robot places from above).
  TrussParams params;
  params.web_order = WebOrder::kFloorFirst;
  TrussJob job = Build(Raw(3000, 488, {P("T1", "LWM1", 1500), P("T1", "LWM2", 900),
                                       P("T1", "LWM3", 3000), P("T1", "LWM4", 600)}),
                       params);
  TrussPlan plan = PlanChecked(job);  // the checker refuses a support placed later
  const Box top = Find(plan, "T1-LWM3").box;
  const Box late = Find(plan, "T1-LWM4").box;
  if (late.z < top.z) {
    EXPECT_TRUE(late.max_x() <= top.x || late.x >= top.max_x()) << "slid under the overhang";
  }
}

TEST(TrussPlacerTest, OneBinPerTrussAndSlotsReusedWhenComplete) {
  // One sorting bin: T2's first part waits in the buffer until T1 is complete
  // and its bin leaves; then T2 gets slot 0.
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T2", "LCT1", 2000),
                                       P("T1", "RCT1", 2000), P("T2", "RCT1", 2000)},
                           /*count=*/1));
  TrussPlan plan = PlanChecked(job);
  ASSERT_EQ(plan.bins.size(), 2u);
  EXPECT_EQ(plan.bins[0].truss_id, "T1");
  EXPECT_EQ(plan.bins[1].truss_id, "T2");
  EXPECT_EQ(plan.bins[1].slot, 0);
  EXPECT_TRUE(plan.bins[0].complete);
  EXPECT_TRUE(plan.bins[1].complete);
  EXPECT_EQ(Find(plan, "T2-LCT1").bin, 1);
  EXPECT_EQ(Find(plan, "T2-LCT1").seq, 3);
  ASSERT_GE(plan.buffer_events.size(), 2u);
  EXPECT_NE(plan.buffer_events[0].reason.find("no free sorting bin"), std::string::npos);
}

TEST(TrussPlacerTest, FourTrussesGetFourBinsInOrderOfAppearance) {
  TrussJob job = Build(Raw(3000, 600, {P("T3", "LWM1", 900), P("T1", "LWM1", 900),
                                       P("T4", "LWM1", 900), P("T2", "LWM1", 900),
                                       P("T1", "RWM1", 900)}));
  TrussPlan plan = PlanChecked(job);
  ASSERT_EQ(plan.bins.size(), 4u);
  EXPECT_EQ(plan.bins[0].truss_id, "T3");
  EXPECT_EQ(plan.bins[1].truss_id, "T1");
  EXPECT_EQ(Find(plan, "T1-RWM1").bin, 1);
  EXPECT_EQ(plan.bins[1].parts.size(), 2u);
}

TEST(TrussPlacerTest, BufferCapacity) {
  // One sorting bin held by T1 until its last part; a buffer of one: T2 waits
  // there, T3 finds it full and is not placed.
  TrussParams one;
  one.buffer_capacity = 1;
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T2", "LCT1", 2000),
                                       P("T3", "LCT1", 2000), P("T1", "RCT1", 2000)},
                           /*count=*/1),
                       one);
  TrussPlan plan = PlanChecked(job);
  EXPECT_EQ(Find(plan, "T2-LCT1").status, PartStatus::kInBin);
  EXPECT_EQ(Find(plan, "T2-LCT1").bin, 1);
  const PartPlacement& t3 = Find(plan, "T3-LCT1");
  EXPECT_EQ(t3.status, PartStatus::kNotPlaced);
  EXPECT_EQ(t3.reason.rfind("buffer full (1 parts)", 0), 0u) << t3.reason;
}

TEST(TrussPlacerTest, PartsWiderThanAHalfAreNotPlaced) {
  TrussPlan plan = PlanChecked(Build(Raw(3000, 600, {P("T1", "LCT1", 2000, 301)})));
  const PartPlacement& p = Find(plan, "T1-LCT1");
  EXPECT_EQ(p.status, PartStatus::kNotPlaced);
  EXPECT_NE(p.reason.find("wider than the half bin"), std::string::npos) << p.reason;
}

TEST(TrussMetricsTest, SideMetricsByHand) {
  // Left: chord 2000 centred [500, 2500] y [511, 600]; web 900 [2400, 3300]
  // y [407, 496] (300 mm overhang). Z_max = 38.
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T1", "LWM1", 900)}));
  TrussPlan plan = PlanChecked(job);
  const SideMetrics& m = plan.bins[0].left;
  const double half = 1500.0 * 600 * 38;
  EXPECT_EQ(m.parts, 2);
  EXPECT_EQ(m.z_max_mm, 38);
  EXPECT_NEAR(m.in_bin_volume_utilisation, (2000 + 600) * 89.0 * 38 / half, 1e-12);
  EXPECT_NEAR(m.overall_volume_utilisation, (2000 + 900) * 89.0 * 38 / half, 1e-12);
  // Bounding boxes: in the bin x [500, 3000], overall x [500, 3300]; y [407, 600].
  EXPECT_NEAR(m.in_bin_packing_density, (2600 * 89.0) / (2500.0 * 193), 1e-12);
  EXPECT_NEAR(m.overall_packing_density, (2900 * 89.0) / (2800.0 * 193), 1e-12);
  EXPECT_EQ(plan.bins[0].right.parts, 0);
  EXPECT_EQ(plan.bins[0].right.in_bin_volume_utilisation, 0);
  EXPECT_NEAR(plan.bins[0].overall_volume_utilisation, 2900 * 89.0 * 38 / (3000.0 * 600 * 38),
              1e-12);
}

TEST(TrussCheckerTest, CatchesBrokenPlans) {
  TrussJob job = Build(Raw(3000, 600, {P("T1", "LCT1", 2000), P("T1", "LCB1", 2400),
                                       P("T1", "LWM1", 900)}));
  const TrussPlan good = PlanTruss(job);
  ASSERT_TRUE(CheckTrussPlan(job, good).empty());
  auto expect_error = [&](TrussPlan bad, const std::string& what) {
    std::vector<std::string> errors = CheckTrussPlan(job, bad);
    bool found = false;
    for (const std::string& e : errors) found |= e.find(what) != std::string::npos;
    EXPECT_TRUE(found) << "expected \"" << what << "\"";
  };
  TrussPlan bad = good;
  bad.parts[2].box.y = 200;  // left web in the right half
  expect_error(bad, "not inside the left half");
  bad = good;
  bad.parts[2].box.x = 2800;  // 200 of 900 inside
  expect_error(bad, "mm inside the bin");
  bad = good;
  bad.parts[2].box.y = 511 - 89 - 5;  // 5 mm from the chord
  expect_error(bad, "< gap 15");
  bad = good;
  bad.parts[1].box.x = 1500;  // LCB1 [1500, 3900] on LCT1 [500, 2500]: c = 2700
  expect_error(bad, "stability factor along the length");
  bad = good;
  bad.parts[2].box.z = 38;
  expect_error(bad, "floats");
  bad = good;
  bad.parts[1].seq = 1;
  expect_error(bad, "seq");
}

}  // namespace
}  // namespace palletplan::truss
