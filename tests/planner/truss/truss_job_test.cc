// BuildTrussJob: every bad field is named with the part and the rule.
#include <cmath>
#include <limits>

#include "gtest/gtest.h"
#include "planner/truss/truss_placer.h"
#include "tests/planner/truss/truss_test_util.h"

namespace palletplan::truss {
namespace {

using testing::P;
using testing::Raw;

RawTrussJob Good() {
  return Raw(3353, 635, {P("T1", "LCT1", 3078), P("T1", "RWS1", 1834), P("T2", "LWM1", 700)});
}

std::string Error(const RawTrussJob& raw, const TrussParams& defaults = {}) {
  auto job = BuildTrussJob(raw, defaults);
  EXPECT_FALSE(job.ok());
  return job.ok() ? "" : std::string(job.status().message());
}

TEST(TrussJobTest, BuildsAndRoundsSizes) {
  RawTrussJob raw = Good();
  raw.parts[0].length_mm = 3077.2;  // rounded up: the planned space holds the part
  raw.bins.length_mm = 3353.9;      // rounded down
  auto job = BuildTrussJob(raw);
  ASSERT_TRUE(job.ok()) << job.status();
  EXPECT_EQ(job->parts[0].length_mm, 3078);
  EXPECT_EQ(job->bin_length_mm, 3353);
  EXPECT_EQ(job->bin_width_mm, 635);
  EXPECT_EQ(job->parts[0].side, PartSide::kLeft);
  EXPECT_EQ(job->parts[0].role, PartRole::kTopChord);
  EXPECT_EQ(job->truss_ids, (std::vector<std::string>{"T1", "T2"}));
  // Thesis defaults when the job's bins block names no rule.
  EXPECT_DOUBLE_EQ(job->params.gap_mm, 15);
  EXPECT_DOUBLE_EQ(job->params.min_inside_fraction, 2.0 / 3.0);
  EXPECT_EQ(job->params.max_layers, 3);
  EXPECT_DOUBLE_EQ(job->params.stability_threshold, 0.10);
}

TEST(TrussJobTest, JobRulesOverrideDefaults) {
  RawTrussJob raw = Good();
  raw.bins.gap_mm = 20;
  raw.bins.max_layers = 2;
  raw.bins.min_inside_fraction = 0.667;
  raw.bins.stability_threshold = 0.2;
  auto job = BuildTrussJob(raw);
  ASSERT_TRUE(job.ok()) << job.status();
  EXPECT_DOUBLE_EQ(job->params.gap_mm, 20);
  EXPECT_EQ(job->params.max_layers, 2);
  EXPECT_DOUBLE_EQ(job->params.min_inside_fraction, 0.667);
  EXPECT_DOUBLE_EQ(job->params.stability_threshold, 0.2);
}

TEST(TrussJobTest, ZeroNegativeNanSizesNameThePart) {
  RawTrussJob raw = Good();
  raw.parts[0].length_mm = 0;
  EXPECT_EQ(Error(raw), "parts[0] (T1-LCT1).length_mm: must be > 0, got 0");
  raw = Good();
  raw.parts[1].width_mm = -5;
  EXPECT_EQ(Error(raw), "parts[1] (T1-RWS1).width_mm: must be > 0, got -5");
  raw = Good();
  raw.parts[2].thickness_mm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Error(raw), "parts[2] (T2-LWM1).thickness_mm: must be a finite number, got nan");
  raw = Good();
  raw.parts[2].weight_kg = 0;
  EXPECT_EQ(Error(raw), "parts[2] (T2-LWM1).weight_kg: must be > 0, got 0");
  raw = Good();
  raw.parts[0].length_mm = 1e9;
  EXPECT_EQ(Error(raw), "parts[0] (T1-LCT1).length_mm: must be <= 100000, got 1e+09");
}

TEST(TrussJobTest, DuplicateAndEmptyIds) {
  RawTrussJob raw = Good();
  raw.parts[2].part_id = "T1-LCT1";
  EXPECT_EQ(Error(raw), "parts[2] (T1-LCT1).part_id: duplicate of parts[0]");
  raw = Good();
  raw.parts[1].part_id = "";
  EXPECT_EQ(Error(raw), "parts[1].part_id: must not be empty");
  raw = Good();
  raw.parts[1].truss_id = "";
  EXPECT_EQ(Error(raw), "parts[1] (T1-RWS1).truss_id: must not be empty");
}

TEST(TrussJobTest, UnknownTruss) {
  RawTrussJob raw = Good();
  raw.truss_ids = {"T1"};
  EXPECT_EQ(Error(raw), "parts[2] (T2-LWM1).truss_id: unknown truss \"T2\" (not in truss_ids)");
  raw.truss_ids = {"T1", "T2"};
  EXPECT_TRUE(BuildTrussJob(raw).ok());
}

TEST(TrussJobTest, BadEnumsAndLabels) {
  RawTrussJob raw = Good();
  raw.parts[1].side = std::nullopt;
  EXPECT_EQ(Error(raw), "parts[1] (T1-RWS1).side: required: LEFT or RIGHT");
  raw = Good();
  raw.parts[1].role = std::nullopt;
  EXPECT_EQ(Error(raw),
            "parts[1] (T1-RWS1).role: required: TOP_CHORD, BOTTOM_CHORD, WEB_MIDDLE or WEB_SIDE");
  raw = Good();
  raw.parts[0].side = PartSide::kRight;
  EXPECT_EQ(Error(raw), "parts[0] (T1-LCT1).label: label \"LCT1\" says LEFT but side is RIGHT");
  raw = Good();
  raw.parts[0].role = PartRole::kWebMiddle;
  EXPECT_EQ(Error(raw),
            "parts[0] (T1-LCT1).label: label \"LCT1\" says TOP_CHORD but role is WEB_MIDDLE");
  raw = Good();
  raw.parts[0].label = "LXT1";
  EXPECT_EQ(Error(raw),
            "parts[0] (T1-LCT1).label: label \"LXT1\" is not of the form (L|R)(CT|CB|WM|WS)<index>");
  raw = Good();
  raw.parts[0].label = "";  // labels are optional
  EXPECT_TRUE(BuildTrussJob(raw).ok());
}

// The rules are checked by the truss option table (truss_options.h), in its
// one wording of a bad value.
TEST(TrussJobTest, BinsAndRules) {
  RawTrussJob raw = Good();
  raw.bins.count = 0;
  EXPECT_EQ(Error(raw), "bins.count: must be >= 1, got 0");
  raw = Good();
  raw.bins.width_mm = 0;
  EXPECT_EQ(Error(raw), "bins.width_mm: must be > 0, got 0");
  raw = Good();
  raw.bins.min_inside_fraction = 1.5;
  EXPECT_EQ(Error(raw), "bins.min_inside_fraction: must be in (0, 1], got 1.5");
  raw = Good();
  raw.bins.max_layers = 2.5;
  EXPECT_EQ(Error(raw), "bins.max_layers: must be a whole number in [1, 1000], got 2.5");
  raw = Good();
  raw.bins.gap_mm = -1;
  EXPECT_EQ(Error(raw), "bins.gap_mm: must be in [0, 100000], got -1");
  raw = Good();
  raw.bins.stability_threshold = std::nan("");
  EXPECT_EQ(Error(raw), "bins.stability_threshold: must be finite, got nan");
  raw = Good();
  raw.parts.clear();
  EXPECT_EQ(Error(raw), "parts: must not be empty");
  TrussParams bad;
  bad.buffer_capacity = -1;
  EXPECT_EQ(Error(Good(), bad), "params.buffer_capacity: must be in [0, 1000000000], got -1");
}

TEST(TrussJobTest, OverLimitsIsResourceExhausted) {
  RawTrussJob raw = Good();
  TrussLimits limits;
  limits.max_parts = 2;
  auto job = BuildTrussJob(raw, {}, limits);
  ASSERT_FALSE(job.ok());
  EXPECT_EQ(job.status().code(), absl::StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace palletplan::truss
