// The stability factor of Azam §3.5.1 against values computed by hand from
// eqs. (1)-(5), and the checker's strip integration against the same.
#include "gtest/gtest.h"
#include "planner/truss/truss_placer.h"
#include "tests/planner/truss/truss_checker.h"

namespace palletplan::truss {
namespace {

// A part of breadth 1 makes A a length, as in the thesis' one-dimensional
// figures; S% = S^Q / (L^2 / 8).
Contact C(int64_t x0, int64_t x1, int64_t y0 = 0, int64_t y1 = 1) { return {x0, x1, y0, y1}; }

TEST(StabilityFactorTest, FullSupportIsOneHundredPercent) {
  const Box part{0, 0, 38, 1200, 1, 38};
  QuadrantFactors q = StabilityFactorX(part, {C(0, 1200)});
  EXPECT_NEAR(q.low, 1.0, 1e-12);
  EXPECT_NEAR(q.high, 1.0, 1e-12);
}

TEST(StabilityFactorTest, Figure14And15ExampleByHand) {
  // P4 = [0, 1200], centroid 600. P1 crosses the centroid ([500, 800]), P2
  // [0, 100] and P3 [250, 350] support the low quadrant only.
  //   low:  P1 100 * 50 + P2 100 * 550 + P3 100 * 300 = 90000
  //   high: P1 200 * 100                              = 20000
  //   L^2 / 8 = 1200^2 / 8 = 180000
  const Box part{0, 0, 38, 1200, 1, 38};
  QuadrantFactors q = StabilityFactorX(part, {C(500, 800), C(0, 100), C(250, 350)});
  EXPECT_NEAR(q.low, 90000.0 / 180000.0, 1e-12);
  EXPECT_NEAR(q.high, 20000.0 / 180000.0, 1e-12);
  EXPECT_NEAR(q.min(), 0.11111111, 1e-8);
}

TEST(StabilityFactorTest, TwoThirdsInsideGivesEightOverSeventyTwo) {
  // A part on the floor with exactly 1/3 overhanging: the overhanging
  // quadrant keeps a contact of L/6 next to the centroid:
  // (L/6)(L/12) / (L^2/8) = 8/72 = 11.1 %, just above the 10 % threshold.
  const Box part{2000, 0, 0, 1200, 1, 38};  // bin floor ends at x = 2800
  QuadrantFactors q = StabilityFactorX(part, {C(2000, 2800)});
  EXPECT_NEAR(q.low, 1.0, 1e-12);
  EXPECT_NEAR(q.high, 8.0 / 72.0, 1e-12);
}

TEST(StabilityFactorTest, UsesAreaOverBreadth) {
  // A contact covering half the part's breadth counts half.
  const Box part{0, 0, 38, 1000, 100, 38};
  QuadrantFactors full = StabilityFactorX(part, {C(0, 1000, 0, 100)});
  QuadrantFactors half = StabilityFactorX(part, {C(0, 1000, 0, 50)});
  EXPECT_NEAR(full.min(), 1.0, 1e-12);
  EXPECT_NEAR(half.low, 0.5, 1e-12);
  EXPECT_NEAR(half.high, 0.5, 1e-12);
  // Across the width the same contact supports one quadrant only.
  QuadrantFactors across = StabilityFactorY(part, {C(0, 1000, 0, 50)});
  EXPECT_NEAR(across.low, 1.0, 1e-12);
  EXPECT_NEAR(across.high, 0.0, 1e-12);
}

TEST(StabilityFactorTest, OneSidedSupportIsZero) {
  const Box part{0, 0, 38, 1000, 1, 38};
  QuadrantFactors q = StabilityFactorX(part, {C(0, 500)});
  EXPECT_NEAR(q.low, 1.0, 1e-12);
  EXPECT_NEAR(q.high, 0.0, 1e-12);
}

TEST(StabilityFactorTest, CheckerStripIntegrationAgrees) {
  // Real boxes: a 2400 part on two supports of 89 mm breadth.
  const Box part{300, 511, 38, 2400, 89, 38};
  const std::vector<Box> supports = {{500, 511, 0, 2000, 89, 38}, {2600, 511, 0, 400, 89, 38}};
  std::vector<Contact> contacts = {{500, 2500, 511, 600}, {2600, 2700, 511, 600}};
  const double closed = StabilityFactorX(part, contacts).min();
  EXPECT_NEAR(testing::StripStabilityX(part, supports, 3000, 600), closed, 1e-9);
  // By hand: c = 1500; low [500, 1500]: 1000 * 500; max 2400^2 / 8 = 720000.
  EXPECT_NEAR(closed, 500000.0 / 720000.0, 1e-12);
}

}  // namespace
}  // namespace palletplan::truss
