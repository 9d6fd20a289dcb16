// The stability replay tests the product promises: every stored plan in
// tests/data/plans/ (plan file + order file in the docs/FORMATS.md shapes) is
// replayed and must get the verdict MANIFEST.txt gives it. Stable plans come
// from the planner and by hand, unstable ones are made so on purpose (their
// reason is statics, see make_plans.py). A *.plan.json without a manifest
// line fails the suite, so a plan cannot be added and forgotten.
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "physics/replay.h"
#include "planner/order.h"
#include "api/plan_files.h"

namespace palletplan::physics {
namespace {

const std::string kPlanDir = std::string(PALLETPLAN_TEST_DATA) + "/plans";

struct StoredPlan {
  std::string plan_file, order_file, expected;
};

void PrintTo(const StoredPlan& p, std::ostream* os) {
  *os << p.plan_file << " (" << p.order_file << ") -> " << p.expected;
}

std::vector<StoredPlan> ReadManifest() {
  std::vector<StoredPlan> out;
  std::ifstream in(kPlanDir + "/MANIFEST.txt");
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    StoredPlan p;
    if (fields >> p.plan_file >> p.order_file >> p.expected) out.push_back(p);
  }
  return out;
}

class StabilityReplayTest : public testing::TestWithParam<StoredPlan> {};

TEST_P(StabilityReplayTest, ReplaysWithTheExpectedVerdict) {
  const StoredPlan& sp = GetParam();
  auto raw = ReadOrderFile(kPlanDir + "/" + sp.order_file);
  ASSERT_TRUE(raw.ok()) << raw.status();
  auto order = BuildOrder(*raw);
  ASSERT_TRUE(order.ok()) << order.status();
  auto plan = ReadPlanFile(kPlanDir + "/" + sp.plan_file, *order);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ReplayParams params;
  params.transport_test = false;  // the verdict is what these tests hold
  auto report = Replay(*plan, params);
  if (sp.expected == "INVALID_ARGUMENT") {
    ASSERT_FALSE(report.ok());
    EXPECT_EQ(report.status().code(), absl::StatusCode::kInvalidArgument) << report.status();
    return;
  }
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_STREQ(VerdictName(report->verdict), sp.expected.c_str()) << report->reason;
  ASSERT_EQ(report->boxes.size(), plan->placements.size());
  int moved = 0;
  for (const BoxMotion& m : report->boxes) moved += m.moved;
  if (sp.expected == "STABLE") {
    EXPECT_EQ(moved, 0);
    EXPECT_EQ(report->first_moved_index, -1);
  } else {
    EXPECT_GE(moved, 1);
    EXPECT_GE(report->first_moved_index, 0);
    EXPECT_FALSE(report->reason.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    StoredPlans, StabilityReplayTest, testing::ValuesIn(ReadManifest()),
    [](const testing::TestParamInfo<StoredPlan>& info) {
      std::string name = info.param.plan_file.substr(0, info.param.plan_file.find('.'));
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(StabilityReplayManifestTest, EveryStoredPlanHasAnExpectedVerdict) {
  std::set<std::string> listed;
  for (const StoredPlan& p : ReadManifest()) {
    listed.insert(p.plan_file);
    EXPECT_TRUE(p.expected == "STABLE" || p.expected == "UNSTABLE" ||
                p.expected == "INVALID_ARGUMENT")
        << p.plan_file << ": " << p.expected;
    EXPECT_TRUE(std::filesystem::exists(kPlanDir + "/" + p.order_file)) << p.order_file;
  }
  int plans = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kPlanDir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 10 || name.substr(name.size() - 10) != ".plan.json") continue;
    ++plans;
    EXPECT_TRUE(listed.count(name)) << name << " has no line in MANIFEST.txt";
  }
  EXPECT_GE(plans, 1);
}

}  // namespace
}  // namespace palletplan::physics
