// Support by statics (planner/statics.h) against the replay: a case that
// bridges a gap between two supports stands where statics says it does, and
// one whose centre of mass lies past its only support falls, in Bullet too.
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "physics/replay.h"
#include "planner/statics.h"

namespace palletplan {
namespace {

Placement P(int seq, Box box, double kg) {
  Placement p;
  p.seq = seq;
  p.sku = "c" + std::to_string(seq);
  p.box = box;
  p.weight_g = static_cast<int64_t>(kg * 1000);
  return p;
}

// Whether statics lets `top` stand on `supports` (contacts where their tops
// meet its base), with the planner's default margin.
bool StaticsSays(const Box& top, const std::vector<Box>& supports) {
  std::vector<Box> contacts;
  for (const Box& s : supports)
    if (s.max_z() == top.z && FootprintOverlap(top, s) > 0)
      contacts.push_back(FootprintIntersection(top, s));
  return StandsOn(SupportRule::kStatics, top, contacts,
                  {top.x + top.size_x / 2.0, top.y + top.size_y / 2.0}, 0.05);
}

physics::Verdict ReplayVerdict(const std::vector<Box>& supports, const Box& top) {
  Plan plan;
  plan.order_id = "bridge";
  plan.pallet = Pallet{1000, 400, 1000, 0};
  int seq = 0;
  for (const Box& s : supports) plan.placements.push_back(P(++seq, s, 10));
  plan.placements.push_back(P(++seq, top, 5));
  physics::ReplayParams params;
  params.transport_test = false;
  auto report = physics::Replay(plan, params);
  EXPECT_TRUE(report.ok()) << report.status();
  return report.ok() ? report->verdict : physics::Verdict::kNotRun;
}

TEST(BridgeStatics, ABridgeOverAGapThatStaticsAcceptsStands) {
  // Supports 300 mm wide with a 200 mm gap; a 700 mm case bridges it, its
  // centre (x = 400) over the gap, inside the hull of its two contacts.
  const std::vector<Box> supports = {{0, 0, 0, 300, 400, 200}, {500, 0, 0, 300, 400, 200}};
  const Box bridge{50, 0, 200, 700, 400, 100};
  ASSERT_TRUE(StaticsSays(bridge, supports));
  EXPECT_EQ(ReplayVerdict(supports, bridge), physics::Verdict::kStable);
}

TEST(BridgeStatics, ABridgeWhoseFarSupportIsLowerFalls) {
  // The same bridge, but the right support is 60 mm lower: the case touches
  // only the left one, its centre 100 mm past that support's edge.
  const std::vector<Box> supports = {{0, 0, 0, 300, 400, 200}, {500, 0, 0, 300, 400, 140}};
  const Box bridge{50, 0, 200, 700, 400, 100};
  ASSERT_FALSE(StaticsSays(bridge, supports));
  EXPECT_EQ(ReplayVerdict(supports, bridge), physics::Verdict::kUnstable);
}

}  // namespace
}  // namespace palletplan
