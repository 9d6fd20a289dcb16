// The generic beam search engine on a toy scheme: subsets of {0..n-1} built
// one element at a time, so different paths reach the same state.
#include <gtest/gtest.h>

#include "planner/beam_search.h"

namespace palletplan {
namespace {

struct SubsetScheme {
  struct State {
    uint32_t bits = 0;
    double value = 0;
  };
  using Child = int;  // the element added
  std::vector<double> weights;
  int max_size;

  void Expand(const State& s, std::vector<Child>& out) {
    if (__builtin_popcount(s.bits) >= max_size) return;
    for (int e = 0; e < static_cast<int>(weights.size()); ++e)
      if (!(s.bits & (1u << e))) out.push_back(e);
  }
  double Score(const State& s, const Child& c) { return s.value + weights[c]; }
  uint64_t Key(const State& s, const Child& c) { return s.bits | (1u << c); }
  double Tiebreak(const Child&) { return 0; }
  State Make(const State& s, const Child& c) { return {s.bits | (1u << c), s.value + weights[c]}; }
  double Score(const State& s) { return s.value; }
};

TEST(BeamSearch, DuplicatesAreRemovedBeforeSelection) {
  SubsetScheme scheme{{5, 4, 3, 2, 1}, 3};
  std::vector<std::vector<uint32_t>> beams;
  auto r = BeamSearch(scheme, SubsetScheme::State{}, 3, StopToken{},
                      [&](int, const std::vector<SubsetScheme::State>& beam) {
                        std::vector<uint32_t> bits;
                        for (auto& s : beam) bits.push_back(s.bits);
                        beams.push_back(bits);
                      });
  ASSERT_EQ(beams.size(), 3u);
  // Second level: {0,1} (9) is reached from {0} and from {1}; without dedupe
  // it would fill two of the three slots. Then {0,2} (8), then of the two 7s
  // the first generated, {0,3}.
  EXPECT_EQ(beams[1], (std::vector<uint32_t>{0b00011, 0b00101, 0b01001}));
  ASSERT_TRUE(r.best_finished.has_value());
  EXPECT_EQ(r.best_finished->bits, 0b00111u);
  EXPECT_DOUBLE_EQ(r.best_finished->value, 12);
  EXPECT_EQ(r.iterations, 3);
}

TEST(BeamSearch, WidthOneIsGreedy) {
  SubsetScheme scheme{{1, 9, 3}, 2};
  auto r = BeamSearch(scheme, SubsetScheme::State{}, 1, StopToken{}, [](int, const auto&) {});
  EXPECT_EQ(r.best_finished->bits, 0b110u);  // 9 first, then 3
}

TEST(BeamSearch, StopReturnsTheFrontier) {
  SubsetScheme scheme{{1, 2, 3}, 3};
  StopSource source;
  source.RequestStop();
  auto r = BeamSearch(scheme, SubsetScheme::State{}, 2, source.token(), [](int, const auto&) {});
  EXPECT_EQ(r.stopped, StopReason::kCancelled);
  EXPECT_FALSE(r.best_finished.has_value());
  ASSERT_TRUE(r.best_frontier.has_value());
  EXPECT_EQ(r.best_frontier->bits, 0u);
}

}  // namespace
}  // namespace palletplan
