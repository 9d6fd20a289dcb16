// palletctl render end to end (the binary, no server): the pictures in
// docs/pictures/ are what the commands that README.md and docs/ name make,
// byte for byte; several plans give several panels; a truss plan is told
// from a pallet plan, a whole order's plan file gives a panel per pallet;
// bad names and bad plans exit 2 and 3 naming why.
#include <fstream>
#include <string>
#include <vector>

#include "api/plan_files.h"
#include "gtest/gtest.h"
#include "palletplan/v1/pallet.pb.h"
#include "tests/clients/subprocess.h"
#include "tests/render/picture_checks.h"

namespace palletplan {
namespace {

using palletplan::testing::RunCommand;
using palletplan::testing::RunResult;

const std::string kData = PALLETPLAN_TEST_DATA;
const std::string kDocs = std::string(PALLETPLAN_SOURCE_DIR) + "/docs/pictures/";

RunResult Render(std::vector<std::string> args) {
  args.insert(args.begin(), {PALLETCTL_PATH, "render"});
  return RunCommand(args);
}

// The commands of README.md ("Pictures") and docs/, from the repository root.
struct DocPicture {
  std::string file;
  std::vector<std::string> args;
};

TEST(RenderCommand, DocsPicturesAreWhatTheirCommandsMake) {
  const std::vector<DocPicture> pictures = {
      {"palDay1R1.svg",
       {"tests/data/plans/planner_palDay1R1.plan.json", "--order",
        "tests/data/orders/palDay1R1.json"}},
      {"tipping_tower.svg",
       {"tests/data/render/tipping_tower.verified.plan.json", "--order",
        "tests/data/render/tipping_tower.order.json"}},
      {"saw-04.svg",
       {"tests/data/render/saw-04.truss-plan.json", "--order", "tests/data/truss/saw-04.json"}},
      {"palDay1R1.png",
       {"tests/data/plans/planner_palDay1R1.plan.json", "--order",
        "tests/data/orders/palDay1R1.json"}},
  };
  const std::string dir = palletplan::testing::MakeTempDir();
  for (const DocPicture& p : pictures) {
    std::vector<std::string> args;
    for (const std::string& a : p.args)
      args.push_back(a.rfind("tests/", 0) == 0 ? std::string(PALLETPLAN_SOURCE_DIR) + "/" + a : a);
    args.insert(args.end(), {"-o", dir + "/" + p.file});
    const RunResult r = Render(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(testing::ReadFileOrDie(dir + "/" + p.file), testing::ReadFileOrDie(kDocs + p.file))
        << "docs/pictures/" << p.file << " is stale: remake it with palletctl render "
        << ::testing::PrintToString(p.args) << " -o docs/pictures/" << p.file
        << " (and the .png beside it where there is one)";
  }
}

TEST(RenderCommand, SeveralPlansOnePanelEachAndHtml) {
  const std::string dir = palletplan::testing::MakeTempDir();
  const RunResult r = Render({kData + "/plans/planner_palDay1R1.plan.json",
                              kData + "/plans/planner_rnd05.plan.json", "-o", dir + "/two.svg",
                              "--seq-numbers", "--colour-by", "weight", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"picture_file\""), std::string::npos) << r.out;
  const auto doc = testing::SvgDoc::Parse(testing::ReadFileOrDie(dir + "/two.svg"));
  ASSERT_NE(doc, nullptr);
  EXPECT_EQ(doc->Select("//s:g[@class='pallet-panel']").size(), 2u);
  EXPECT_EQ(doc->Select("//s:g[@class='legend']").at(0).at("data-colour-by"), "weight");

  const RunResult h = Render({kData + "/plans/planner_rnd05.plan.json", "-o", dir + "/one.html"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(testing::ReadFileOrDie(dir + "/one.html").find("palletplan-scene"), std::string::npos);
}

// A whole order's plan file (palletctl plan -o): one panel per pallet, and
// beside a single Plan file its pallets come first.
TEST(RenderCommand, AWholeOrderPlanFileGivesAPanelPerPallet) {
  const std::string dir = palletplan::testing::MakeTempDir();
  v1::PlanOrderResponse order;
  for (const char* name : {"planner_palDay1R1", "planner_rnd05"}) {
    ASSERT_TRUE(ReadJsonFile(kData + "/plans/" + name + ".plan.json", order.add_pallets()).ok());
  }
  order.mutable_metrics()->set_pallets(2);
  ASSERT_TRUE(WriteJsonFile(dir + "/order.plan.json", order).ok());
  RunResult r = Render({dir + "/order.plan.json", "-o", dir + "/order.svg"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = testing::SvgDoc::Parse(testing::ReadFileOrDie(dir + "/order.svg"));
  ASSERT_NE(doc, nullptr);
  EXPECT_EQ(doc->Select("//s:g[@class='pallet-panel']").size(), 2u);
  r = Render({dir + "/order.plan.json", kData + "/plans/planner_palDay1R1.plan.json", "-o",
              dir + "/three.svg"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = testing::SvgDoc::Parse(testing::ReadFileOrDie(dir + "/three.svg"));
  ASSERT_NE(doc, nullptr);
  EXPECT_EQ(doc->Select("//s:g[@class='pallet-panel']").size(), 3u);
}

TEST(RenderCommand, ATrussPlanIsDrawnBinByBin) {
  const std::string dir = palletplan::testing::MakeTempDir();
  const RunResult r = Render({kData + "/render/saw-04.truss-plan.json", "-o", dir + "/t.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(testing::DecodePng(testing::ReadFileOrDie(dir + "/t.png")).ok());
  const RunResult two = Render({kData + "/render/saw-04.truss-plan.json",
                                kData + "/plans/planner_rnd05.plan.json", "-o", dir + "/t.svg"});
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("truss plan is drawn alone"), std::string::npos) << two.err;
}

TEST(RenderCommand, BadNamesAndPlansSayWhy) {
  const std::string dir = palletplan::testing::MakeTempDir();
  RunResult r = Render({kData + "/plans/planner_rnd05.plan.json", "-o", dir + "/x.jpg"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".svg, .png or .html"), std::string::npos) << r.err;

  std::string plan = testing::ReadFileOrDie(kData + "/plans/planner_rnd05.plan.json");
  const size_t at = plan.find("\"size_x_mm\"");
  ASSERT_NE(at, std::string::npos);
  plan.replace(at, plan.find(',', at) - at, "\"size_x_mm\": -4");
  std::ofstream(dir + "/bad.plan.json") << plan;
  r = Render({dir + "/bad.plan.json", "-o", dir + "/bad.svg"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("placements[0].size_x_mm: must be finite and > 0, got -4"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/bad.svg").good());
}

}  // namespace
}  // namespace palletplan
