// The saw files (copies of shared/data/truss): every part is placed or
// reported with a reason, every plan passes the independent checker, parts
// too long for the 2/3 rule say so, and the share placed does not fall below
// the committed baseline.
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "planner/truss/truss_json.h"
#include "planner/truss/truss_placer.h"
#include "tests/planner/truss/truss_checker.h"

namespace palletplan::truss {
namespace {

std::string DataPath(const std::string& name) {
  return std::string(PALLETPLAN_TEST_DATA) + "/truss/" + name;
}

struct SawCase {
  const char* file;
  int parts;
  int min_in_bin;  // committed baseline (thesis rules, default params)
};

class SawFileTest : public ::testing::TestWithParam<SawCase> {};

TEST_P(SawFileTest, EveryPartPlacedOrExplainedAndCheckerPasses) {
  const SawCase& c = GetParam();
  auto raw = ReadTrussJobFile(DataPath(c.file));
  ASSERT_TRUE(raw.ok()) << raw.status();
  auto job = BuildTrussJob(*raw);
  ASSERT_TRUE(job.ok()) << job.status();
  ASSERT_EQ(static_cast<int>(job->parts.size()), c.parts);
  // The file's rules (min_inside_fraction 0.667) reached the job.
  EXPECT_DOUBLE_EQ(job->params.min_inside_fraction, 0.667);

  const TrussPlan plan = PlanTruss(*job);
  for (const std::string& e : testing::CheckTrussPlan(*job, plan)) ADD_FAILURE() << e;

  int in_bin = 0;
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PartPlacement& p = plan.parts[i];
    const TrussPart& part = job->parts[i];
    if (p.status == PartStatus::kInBin) {
      ++in_bin;
      continue;
    }
    EXPECT_FALSE(p.reason.empty()) << part.part_id;
    if (part.length_mm > 1.5 * job->bin_length_mm) {
      EXPECT_EQ(p.status, PartStatus::kNotPlaced) << part.part_id;
      EXPECT_NE(p.reason.find("cannot keep 66.7 % of its length inside the bin"), std::string::npos) << p.reason;
    }
  }
  EXPECT_GE(in_bin, c.min_in_bin);
  // One bin per truss, four trusses, four bins.
  EXPECT_EQ(plan.bins.size(), 4u);
  for (const TrussBin& b : plan.bins) {
    EXPECT_GT(b.left.parts + b.right.parts, 0);
    EXPECT_GT(b.left.in_bin_volume_utilisation, 0);
    EXPECT_LE(b.left.in_bin_volume_utilisation, b.left.overall_volume_utilisation);
    EXPECT_LE(b.left.in_bin_packing_density, 1.0);
    EXPECT_LE(b.right.overall_packing_density, 1.0);
  }
  // Same job, same plan.
  const TrussPlan again = PlanTruss(*job);
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    EXPECT_EQ(again.parts[i].box, plan.parts[i].box);
    EXPECT_EQ(again.parts[i].seq, plan.parts[i].seq);
  }
}

// Baselines measured with the default parameters when this test was written
// (docs/BENCHMARKS.md); a change that places fewer parts fails here.
INSTANTIATE_TEST_SUITE_P(Saw, SawFileTest,
                         ::testing::Values(SawCase{"saw-01.json", 59, 54},
                                           SawCase{"saw-02.json", 54, 53},
                                           SawCase{"saw-03.json", 52, 48},
                                           SawCase{"saw-04.json", 61, 61},
                                           SawCase{"saw-05.json", 59, 59},
                                           SawCase{"saw-06.json", 49, 48}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           n.resize(n.find('.'));  // "saw-01"
                           n[3] = '_';
                           return n;
                         });

TEST(TrussJsonTest, PlanJsonHasTheFormatsKeys) {
  auto raw = ReadTrussJobFile(DataPath("saw-01.json"));
  ASSERT_TRUE(raw.ok()) << raw.status();
  auto job = BuildTrussJob(*raw);
  ASSERT_TRUE(job.ok());
  const std::string json = TrussPlanToJson(*job, PlanTruss(*job), /*pretty=*/false);
  for (const char* key : {"\"part_id\"", "\"bin\"", "\"seq\"", "\"x_mm\"", "\"size_z_mm\"",
                          "\"in_bin_volume_utilisation\"", "\"overall_packing_density\"",
                          "\"verdict\"", "\"buffer_events\"", "\"status\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // Every part has every key; outside a bin the box is zeros (the shape of
  // palletd's truss plans).
  int outside = 0;
  const nlohmann::json doc = nlohmann::json::parse(json);
  for (const auto& part : doc["parts"]) {
    for (const char* key : {"x_mm", "y_mm", "z_mm", "size_x_mm", "size_y_mm", "size_z_mm",
                            "layer", "stability_x", "stability_y", "reason"}) {
      ASSERT_TRUE(part.contains(key)) << part["part_id"] << " " << key;
    }
    if (part["status"] == "IN_BIN") continue;
    ++outside;
    EXPECT_EQ(part["size_x_mm"], 0) << part["part_id"];
    EXPECT_EQ(part["layer"], 0) << part["part_id"];
  }
  EXPECT_GT(outside, 0);  // saw-01 has parts too long for a bin
  EXPECT_TRUE(LooksLikeTrussJob("{\"bins\": {}, \"parts\": []}"));
  EXPECT_TRUE(LooksLikeTrussJob("{\"parts\": []}"));  // then "bins: required"
  EXPECT_FALSE(LooksLikeTrussJob("{\"pallet\": {}, \"items\": []}"));
}

TEST(TrussJsonTest, ParseErrorsNameTheKey) {
  auto bad = ParseTrussJobJson("{\"bins\": {\"count\": 4}, \"parts\": [{\"length_mm\": \"x\"}]}",
                               "job.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "job.json: parts[0].length_mm: must be a number");
  // A job of one part "a" with the given side / role keys.
  auto one_part = [](const std::string& side_and_role) {
    return ParseTrussJobJson(
        "{\"bins\": {\"count\": 4, \"length_mm\": 3000, \"width_mm\": 600}, \"parts\": "
        "[{\"part_id\": \"a\", \"truss_id\": \"T\", " +
        side_and_role +
        " \"length_mm\": 1, \"width_mm\": 1, \"thickness_mm\": 1, \"weight_kg\": 1}]}");
  };
  auto side = one_part("\"side\": \"UP\", \"role\": \"WEB_SIDE\",");
  ASSERT_FALSE(side.ok());
  EXPECT_EQ(side.status().message(),
            "job: parts[0] (a).side: unknown value \"UP\" (must be LEFT or RIGHT)");
  auto no_bins = ParseTrussJobJson("{\"parts\": []}");
  ASSERT_FALSE(no_bins.ok());
  EXPECT_EQ(no_bins.status().message(), "job: bins: required");
  auto missing = one_part("\"side\": \"LEFT\",");
  ASSERT_TRUE(missing.ok()) << missing.status();
  auto job = BuildTrussJob(*missing);
  ASSERT_FALSE(job.ok());
  EXPECT_EQ(job.status().message(),
            "parts[0] (a).role: required: TOP_CHORD, BOTTOM_CHORD, WEB_MIDDLE or WEB_SIDE");
  EXPECT_FALSE(ParseTrussJobJson("{not json").ok());
}

// As palletd's readers: a misspelt key is an error, not a default.
TEST(TrussJsonTest, UnknownKeysAreErrors) {
  auto gap = ParseTrussJobJson("{\"bins\": {\"count\": 1, \"gap_m\": 10}, \"parts\": []}",
                               "job.json");
  ASSERT_FALSE(gap.ok());
  EXPECT_EQ(std::string(gap.status().message())
                .rfind("job.json: bins.gap_m: unknown key (known: count,", 0),
            0u)
      << gap.status();
  auto part = ParseTrussJobJson(
      "{\"bins\": {\"count\": 1}, \"parts\": [{\"part_id\": \"a\", \"lenght_mm\": 5}]}");
  ASSERT_FALSE(part.ok());
  EXPECT_NE(part.status().message().find("parts[0].lenght_mm"), std::string::npos)
      << part.status();
  auto options = ParseTrussJobJson(
      "{\"bins\": {\"count\": 1}, \"parts\": [], \"options\": {\"skip_replay\": true}}");
  ASSERT_FALSE(options.ok());
  EXPECT_NE(options.status().message().find("options: not read from a truss job file"),
            std::string::npos)
      << options.status();
}

}  // namespace
}  // namespace palletplan::truss
