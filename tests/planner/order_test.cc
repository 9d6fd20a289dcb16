// BuildOrder: validation at the door, errors naming the bad field.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/order.h"
#include "tests/planner/test_orders.h"

namespace palletplan {
namespace {

using testing::OrderMaker;

std::string ErrorOf(const RawOrder& raw, OrderLimits limits = {}) {
  absl::StatusOr<Order> o = BuildOrder(raw, limits);
  return o.ok() ? "" : std::string(o.status().message());
}

TEST(BuildOrder, ValidOrderConverts) {
  OrderMaker m(1200, 800, 1500, 1000);
  m.Add("A", 400.2, 300, 250, 12, 8.5, 60);
  absl::StatusOr<Order> o = BuildOrder(m.raw);
  ASSERT_TRUE(o.ok()) << o.status();
  const CaseType& c = o->case_types[0];
  EXPECT_EQ(c.length_mm, 401);  // box sides round up
  EXPECT_EQ(c.weight_g, 8500);
  EXPECT_EQ(c.max_load_on_top_g, 60000);
  EXPECT_TRUE(c.allowed_up[static_cast<int>(Side::kHeight)]);
  EXPECT_FALSE(c.allowed_up[static_cast<int>(Side::kLength)]);
  EXPECT_EQ(o->pallet.max_load_weight_g, 1000000);
  EXPECT_EQ(o->total_boxes(), 12);
}

struct BadCase {
  const char* name;
  void (*mutate)(RawOrder&);
  const char* expected;  // substring of the message
};

class BuildOrderRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(BuildOrderRejects, NamesTheField) {
  OrderMaker m(1200, 800, 1500);
  m.Add("A", 400, 300, 250, 4).Add("B", 300, 200, 100, 4);
  GetParam().mutate(m.raw);
  EXPECT_NE(ErrorOf(m.raw).find(GetParam().expected), std::string::npos) << ErrorOf(m.raw);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BuildOrderRejects,
    ::testing::Values(
        BadCase{"negative", [](RawOrder& r) { r.items[1].length_mm = -5; },
                "items[1].length_mm: must be > 0, got -5"},
        BadCase{"zero", [](RawOrder& r) { r.items[0].height_mm = 0; },
                "items[0].height_mm: must be > 0"},
        BadCase{"nan", [](RawOrder& r) { r.items[0].width_mm = NAN; },
                "items[0].width_mm: must be a finite number, got NaN"},
        BadCase{"huge", [](RawOrder& r) { r.items[0].width_mm = 1e12; },
                "items[0].width_mm: must be <="},
        BadCase{"empty", [](RawOrder& r) { r.items.clear(); }, "items: must not be empty"},
        BadCase{"quantity", [](RawOrder& r) { r.items[1].quantity = 0; },
                "items[1].quantity: must be > 0"},
        BadCase{"enum", [](RawOrder& r) { r.items[0].allowed_up = {std::nullopt}; },
                "items[0].allowed_up[0]"},
        BadCase{"too big",
                [](RawOrder& r) {
                  r.items[1].length_mm = 1300;
                  r.reject_unfit = true;
                },
                "items[1]: case 1300 x 200 x 100 mm does not fit"},
        BadCase{"duplicate", [](RawOrder& r) { r.items[1].sku.assign(1, 'A'); },
                "items[1].sku: must be unique"},
        BadCase{"pallet", [](RawOrder& r) { r.pallet.width_mm = -1; },
                "pallet.width_mm: must be > 0"},
        BadCase{"weight", [](RawOrder& r) { r.items[0].weight_kg = 0; },
                "items[0].weight_kg: must be > 0"}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& c : n)
        if (c == ' ') c = '_';
      return n;
    });

TEST(BuildOrder, TooManyBoxesIsResourceExhausted) {
  OrderMaker m(1200, 800, 1500);
  m.Add("A", 400, 300, 250, 30).Add("B", 400, 300, 250, 30);
  OrderLimits limits;
  limits.max_boxes = 50;
  absl::StatusOr<Order> o = BuildOrder(m.raw, limits);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.status().code(), absl::StatusCode::kResourceExhausted);
  // The order's total, not the running count where it passed the limit.
  EXPECT_NE(o.status().message().find("got 60"), std::string::npos) << o.status();
}

TEST(BuildOrder, LyingDownAllowedMakesALongCaseFit) {
  OrderMaker m(1200, 800, 300);
  m.Add("A", 200, 200, 600, 1);  // upright it is taller than 300
  m.raw.reject_unfit = true;
  EXPECT_NE(ErrorOf(m.raw).find("does not fit"), std::string::npos);
  m.raw.items[0].allowed_up = {Side::kLength};
  EXPECT_EQ(ErrorOf(m.raw), "");
}

TEST(BuildOrder, AnUnfitCaseStaysInTheOrderWithItsReason) {
  // Without reject_unfit the order builds; the planner reports the case.
  OrderMaker m(1200, 800, 300, 50);
  m.Add("A", 200, 200, 600, 1).Add("B", 100, 100, 100, 2).Add("H", 100, 100, 100, 1, 60);
  const Order order = m.Build();
  ASSERT_EQ(order.case_types.size(), 3u);
  EXPECT_NE(UnfitReason(order, 0).find("does not fit on the pallet 1200 x 800 x 300 mm"),
            std::string::npos);
  EXPECT_EQ(UnfitReason(order, 1), "");
  EXPECT_NE(UnfitReason(order, 2).find("60 kg is more than the pallet's max load weight of 50 kg"),
            std::string::npos);
  m.raw.reject_unfit = true;
  EXPECT_NE(ErrorOf(m.raw).find("items[0]: case 200 x 200 x 600 mm does not fit"),
            std::string::npos);
}

}  // namespace
}  // namespace palletplan
