// The incremental loading order against the sequencer: groups of boxes
// added one after another always give an order in which every box is free
// from some approach when it is put down, and the sequencer agrees the plan
// is robot-packable.
#include "planner/robot_access.h"

#include <gtest/gtest.h>

#include <random>

#include "planner/sequence/loading_sequence.h"

namespace palletplan::robot {
namespace {

class EachModel : public ::testing::TestWithParam<RobotModel> {};
INSTANTIATE_TEST_SUITE_P(Models, EachModel,
                         ::testing::Values(RobotModel::kOneSided, RobotModel::kMultiSided,
                                           RobotModel::kTopFront),
                         [](const auto& info) { return std::string(RobotModelName(info.param)); });

TEST_P(EachModel, GroupsAddedInAnyPlaceKeepALoadingOrder) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    // A 6 x 6 x 4 grid of 100 mm cells; groups are rows of 1-3 cells put
    // down column by column wherever the column is lowest (as from above).
    std::vector<int> height(36, 0);
    LoadingOrder order(GetParam());
    std::vector<Box> boxes;
    int refused = 0;
    for (int step = 0; step < 40; ++step) {
      const int x = uni(0, 5), y = uni(0, 5), len = uni(1, 3);
      std::vector<Box> group;
      int z = 0;
      for (int k = 0; k < len && x + k < 6; ++k) z = std::max(z, height[(x + k) * 6 + y]);
      if (z >= 4) continue;
      for (int k = 0; k < len && x + k < 6; ++k)
        group.push_back(Box{(x + k) * 100, y * 100, z * 100, 100, 100, 100});
      const std::vector<uint8_t> internal = order.InternalMasks(group);
      const int pos = order.FindPosition(boxes, group, internal);
      if (pos < 0) {
        ++refused;
        continue;
      }
      order.Insert(boxes, group, internal, pos);
      for (const Box& b : group) {
        boxes.push_back(b);
        height[(b.x / 100) * 6 + y] = z + 1;
      }
    }
    ASSERT_EQ(order.order().size(), boxes.size());
    // Every box, put down in this order, is free from some approach of the
    // model (loading_sequence.h's IsAccessible), and its mask says which.
    std::vector<Box> placed;
    for (int32_t k : order.order()) {
      ASSERT_NE(order.free_mask()[k], 0) << "seed " << seed;
      bool free = false;
      for (int g = 0; g < 4; ++g)
        if ((order.free_mask()[k] >> g) & 1)
          free |= sequence::IsAccessible(placed, boxes[k], order.approach(g));
      EXPECT_TRUE(free) << "seed " << seed << " box " << k;
      placed.push_back(boxes[k]);
    }
    EXPECT_TRUE(std::holds_alternative<sequence::LoadingSequence>(
        sequence::Sequence(boxes, GetParam())));
  }
}

TEST(LoadingOrder, AGroupGoesBeforeTheBoxesItWouldBlock) {
  // One-sided robot (front and right free). A box at x = 200 first; then a
  // box at x = 0 left of it: put down last it would be blocked by the box on
  // its right, so it goes first.
  LoadingOrder order(RobotModel::kOneSided);
  std::vector<Box> boxes;
  const std::vector<Box> right = {Box{200, 0, 0, 100, 100, 100}};
  order.Insert(boxes, right, order.InternalMasks(right), order.FindPosition(boxes, right, order.InternalMasks(right)));
  boxes.push_back(right[0]);
  const std::vector<Box> left = {Box{0, 0, 0, 100, 100, 100}};
  const int pos = order.FindPosition(boxes, left, order.InternalMasks(left));
  EXPECT_EQ(pos, 0);
  order.Insert(boxes, left, order.InternalMasks(left), pos);
  boxes.push_back(left[0]);
  EXPECT_EQ(order.order(), (std::vector<int32_t>{1, 0}));
  // A box on top of both must come after both.
  const std::vector<Box> top = {Box{0, 0, 100, 300, 100, 100}};
  EXPECT_EQ(order.FindPosition(boxes, top, order.InternalMasks(top)), 2);
}

}  // namespace
}  // namespace palletplan::robot
