// The support rules against hand statics: where must a case stand, and
// where not, under each rule.
#include "planner/statics.h"

#include <gtest/gtest.h>

namespace palletplan {
namespace {

Point2 Centre(const Box& b) { return {b.x + b.size_x / 2.0, b.y + b.size_y / 2.0}; }

TEST(Statics, ABridgeOverAGapStandsWhenItsCentreIsOverTheSupportPolygon) {
  // Supports under x in [0, 300) and [500, 800); a 700 mm case from x = 50
  // bridges the 200 mm gap. Its centre (400) is inside the hull [50, 750].
  const Box bridge{50, 0, 200, 700, 400, 100};
  const std::vector<Box> contacts = {{50, 0, 200, 250, 400, 0}, {500, 0, 200, 250, 400, 0}};
  EXPECT_TRUE(StandsOn(SupportRule::kStatics, bridge, contacts, Centre(bridge), 0.05));
  // Two opposite edges rest on something (left and right): the Schuster
  // rule takes it too; the quadrant rule needs contact around the centre.
  EXPECT_TRUE(StandsOn(SupportRule::kOppositeEdges, bridge, contacts, Centre(bridge), 0.05));
  EXPECT_TRUE(StandsOn(SupportRule::kQuadrants, bridge, contacts, Centre(bridge), 0.05));
}

TEST(Statics, ACaseWhoseCentreIsPastItsOnlySupportDoesNotStand) {
  // On [0, 300) only (the other support is lower): the centre at 400 is
  // 100 mm outside the contact.
  const Box box{50, 0, 200, 700, 400, 100};
  const std::vector<Box> contacts = {{50, 0, 200, 250, 400, 0}};
  for (SupportRule r : {SupportRule::kStatics, SupportRule::kQuadrants, SupportRule::kOppositeEdges})
    EXPECT_FALSE(StandsOn(r, box, contacts, Centre(box), 0.0)) << SupportRuleName(r);
}

TEST(Statics, TheMarginIsAShareOfTheShorterSide) {
  // A 400 x 200 case over a support that ends 15 mm past its centre: with
  // margin 0.05 of the shorter side (10 mm) it stands, with 0.1 (20 mm) not.
  const Box box{0, 0, 100, 400, 200, 100};
  const std::vector<Box> contacts = {{0, 0, 100, 215, 200, 0}};
  EXPECT_TRUE(StandsOn(SupportRule::kStatics, box, contacts, Centre(box), 0.05));
  EXPECT_FALSE(StandsOn(SupportRule::kStatics, box, contacts, Centre(box), 0.10));
  // An off-centre load moves the centre of mass: towards the overhang it falls.
  EXPECT_FALSE(StandsOn(SupportRule::kStatics, box, contacts, {230, 100}, 0.0));
}

TEST(Statics, AFullySupportedBaseAlwaysStands) {
  const Box box{0, 0, 100, 400, 200, 100};
  const std::vector<Box> contacts = {{0, 0, 100, 200, 200, 0}, {200, 0, 100, 200, 200, 0}};
  // Even with the centre of mass at the very edge (a load on the rim).
  EXPECT_TRUE(StandsOn(SupportRule::kStatics, box, contacts, {399, 100}, 0.15));
}

TEST(Statics, OppositeEdgesNeedsTwoOppositeEdges) {
  // 600 x 600 on a 500 x 500 support at the corner: the centre (300, 300)
  // is well inside, but only the left and front edges are supported.
  const Box box{0, 0, 100, 600, 600, 100};
  const std::vector<Box> contacts = {{0, 0, 100, 500, 500, 0}};
  EXPECT_FALSE(StandsOn(SupportRule::kOppositeEdges, box, contacts, Centre(box), 0.05));
  EXPECT_TRUE(StandsOn(SupportRule::kStatics, box, contacts, Centre(box), 0.05));
}

TEST(Statics, LoadsPassDownByContactArea) {
  // Box 2 stands on boxes 0 and 1 (contact 3:1); a 4 kg load on box 2 gives
  // them 3 and 1 kg, each once.
  const std::vector<Box> boxes = {{0, 0, 0, 300, 100, 100}, {300, 0, 0, 100, 100, 100},
                                  {0, 0, 100, 400, 100, 100}};
  const std::vector<std::vector<Support>> supports = {
      {{Support::kDeck, 30000}}, {{Support::kDeck, 10000}}, {{0, 30000}, {1, 10000}}};
  std::vector<double> got(3, 0);
  const bool ok = WalkLoad(
      4000.0, boxes[2], supports[2], [&](int32_t k) -> const Box& { return boxes[k]; },
      [&](int32_t k) -> std::span<const Support> { return supports[k]; },
      [](int32_t) { return false; },
      [&](int32_t k, const Load& l) {
        got[k] += l.g;
        return true;
      });
  EXPECT_TRUE(ok);
  EXPECT_NEAR(got[0], 3000, 1e-9);
  EXPECT_NEAR(got[1], 1000, 1e-9);
  EXPECT_EQ(got[2], 0);
}

}  // namespace
}  // namespace palletplan
