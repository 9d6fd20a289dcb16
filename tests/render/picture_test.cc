// The SVG and PNG pictures, read back with libxml2 and cairo: the boxes
// and colours are the plan's, each view's extent is the pallet's, the
// UNSTABLE marks and transport arrows are those of the replay report,
// several pallets give several panels, a truss plan gives every bin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "api/plan_files.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "render/proto/from_proto.h"
#include "render/render.h"
#include "tests/render/picture_checks.h"

namespace palletplan::render {
namespace {

using testing::ParseHex;
using testing::SvgDoc;
using Attrs = std::map<std::string, std::string>;

const std::string kData = PALLETPLAN_TEST_DATA;
const std::string kPlan = kData + "/plans/planner_palDay1R1.plan.json";
const std::string kOrder = kData + "/orders/palDay1R1.json";
const std::string kTipping = kData + "/render/tipping_tower.verified.plan.json";
const std::string kTippingOrder = kData + "/render/tipping_tower.order.json";

PalletScene Scene(const std::string& plan, const std::string& order = "") {
  const v1::PlanPalletRequest o =
      order.empty() ? v1::PlanPalletRequest() : testing::ReadOrderOrDie(order);
  absl::StatusOr<PalletScene> s =
      PalletSceneFromProto(testing::ReadPlanOrDie(plan), order.empty() ? nullptr : &o);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *s : PalletScene();
}

std::string Svg(const std::vector<PalletScene>& scenes, const RenderOptions& options = {}) {
  absl::StatusOr<std::string> svg = RenderPallets(scenes, Format::kSvg, options);
  EXPECT_TRUE(svg.ok()) << svg.status();
  return svg.ok() ? *svg : "";
}

double D(const Attrs& a, const std::string& key) { return std::stod(a.at(key)); }

// Bounding box {minx, miny, maxx, maxy} of an SVG points list.
std::vector<double> PointsBox(const std::string& points) {
  std::vector<double> b = {1e300, 1e300, -1e300, -1e300};
  std::stringstream s(points);
  std::string pair;
  while (s >> pair) {
    const size_t comma = pair.find(',');
    const double x = std::stod(pair.substr(0, comma)), y = std::stod(pair.substr(comma + 1));
    b[0] = std::min(b[0], x), b[1] = std::min(b[1], y), b[2] = std::max(b[2], x),
    b[3] = std::max(b[3], y);
  }
  return b;
}

TEST(PalletSvg, IsXmlWithThePlansBoxesAndSkuColours) {
  const v1::Plan plan = testing::ReadPlanOrDie(kPlan);
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({Scene(kPlan, kOrder)}));
  ASSERT_NE(doc, nullptr);
  std::map<std::string, int> plan_count;
  for (const v1::Placement& p : plan.placements()) ++plan_count[p.sku()];

  // Legend: one entry per sku, with the plan's count; colours differ.
  std::map<std::string, std::string> legend;
  for (const Attrs& e : doc->Select("//s:g[@class='legend-entry']")) {
    legend[e.at("data-label")] = e.at("data-colour");
    EXPECT_EQ(std::stoi(e.at("data-count")), plan_count[e.at("data-label")]) << e.at("data-label");
  }
  ASSERT_EQ(legend.size(), plan_count.size());
  EXPECT_NE(legend["3"], legend["4"]);

  // Isometric view: every box once (a box cut by the painter keeps its
  // seq), its top face in its sku's colour.
  const auto iso = doc->Select("//s:g[@data-view='iso']//s:g[contains(@class,'box')]");
  std::set<int> seqs;
  std::map<std::string, int> seen;
  for (const Attrs& b : iso) {
    if (seqs.insert(std::stoi(b.at("data-seq"))).second) ++seen[b.at("data-sku")];
  }
  EXPECT_EQ(seqs.size(), static_cast<size_t>(plan.placements_size()));
  EXPECT_EQ(seen, plan_count);
  for (const auto& [sku, colour] : legend) {
    const auto tops = doc->Select("//s:g[@data-view='iso']//s:g[@data-sku='" + sku +
                                  "']/s:polygon[@class='top']");
    ASSERT_FALSE(tops.empty()) << sku;
    for (const Attrs& t : tops) EXPECT_EQ(t.at("fill"), colour) << sku;
  }
  // Front, side and layer views show every box too.
  for (const char* view : {"front", "side"}) {
    EXPECT_EQ(
        doc->Select(std::string("//s:g[@data-view='") + view + "']/s:rect[@class='box']").size(),
        static_cast<size_t>(plan.placements_size()))
        << view;
  }
  EXPECT_EQ(doc->Select("//s:g[@data-view='layer']/s:rect[@class='box']").size(),
            static_cast<size_t>(plan.placements_size()));
  // Tooltips carry the details.
  const auto titles = doc->Texts("//s:g[@data-view='iso']/s:g/s:title");
  ASSERT_FALSE(titles.empty());
  EXPECT_NE(titles[0].find("support"), std::string::npos) << titles[0];
  EXPECT_NE(titles[0].find("approach FRONT_RIGHT"), std::string::npos) << titles[0];
}

TEST(PalletSvg, EachViewsExtentIsThePallets) {
  const PalletScene scene = Scene(kPlan, kOrder);
  const double L = scene.pallet.length_mm, W = scene.pallet.width_mm,
               H = scene.pallet.max_load_height_mm;
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({scene}));
  ASSERT_NE(doc, nullptr);
  const double tol = 0.11;  // coordinates carry one decimal
  for (const auto& [view, width_mm, height_mm] :
       {std::tuple{"front", L, H}, std::tuple{"side", W, H}, std::tuple{"layer", L, W}}) {
    const auto views = doc->Select(std::string("//s:g[@data-view='") + view + "']");
    ASSERT_FALSE(views.empty()) << view;
    const auto outlines =
        doc->Select(std::string("//s:g[@data-view='") + view + "']/s:rect[@class='outline']");
    ASSERT_EQ(outlines.size(), views.size()) << view;
    for (size_t i = 0; i < views.size(); ++i) {
      const double s = D(views[i], "data-px-per-mm");
      EXPECT_NEAR(D(outlines[i], "width"), width_mm * s, tol) << view;
      EXPECT_NEAR(D(outlines[i], "height"), height_mm * s, tol) << view;
    }
    // Every box of a valid plan lies inside its view's outline.
    const Attrs o = outlines[0];
    for (const Attrs& b :
         doc->Select(std::string("(//s:g[@data-view='") + view + "'])[1]/s:rect[@class='box']")) {
      EXPECT_GE(D(b, "x"), D(o, "x") - tol) << view;
      EXPECT_LE(D(b, "x") + D(b, "width"), D(o, "x") + D(o, "width") + tol) << view;
      EXPECT_GE(D(b, "y"), D(o, "y") - tol) << view;
      EXPECT_LE(D(b, "y") + D(b, "height"), D(o, "y") + D(o, "height") + tol) << view;
    }
  }
  // Isometric: the outline of the L x W x H envelope spans (L + W) / sqrt 2
  // across and (L + W + 2 H) / sqrt 6 down.
  const auto iso = doc->Select("//s:g[@data-view='iso']");
  ASSERT_EQ(iso.size(), 1u);
  const double s = D(iso[0], "data-px-per-mm");
  const auto env =
      doc->Select("//s:g[@data-view='iso']/s:polyline[contains(@class,'envelope-outline')]");
  ASSERT_EQ(env.size(), 1u);
  const std::vector<double> b = PointsBox(env[0].at("points"));
  EXPECT_NEAR(b[2] - b[0], (L + W) / std::sqrt(2.0) * s, 2 * tol);
  EXPECT_NEAR(b[3] - b[1], (L + W + 2 * H) / std::sqrt(6.0) * s, 2 * tol);
  // The height limit is drawn in every elevation.
  EXPECT_EQ(
      doc->Select("//s:g[@data-view='front' or @data-view='side']/s:line[@class='height-limit']")
          .size(),
      2u);
}

TEST(PalletSvg, TransportLevelsAreArrowsWithNumbers) {
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({Scene(kPlan, kOrder)}));
  ASSERT_NE(doc, nullptr);
  std::map<std::string, std::string> held;
  for (const Attrs& a : doc->Select("//s:g[@class='transport']/s:g[@class='arrow']")) {
    held[a.at("data-direction")] = a.at("data-held-g");
  }
  const std::map<std::string, std::string> want = {
      {"+x", "0.45 g"}, {"-x", "0.45 g"}, {"+y", "0.45 g"}, {"-y", "0.45 g"}};
  EXPECT_EQ(held, want);
  EXPECT_EQ(doc->Select("//s:g[@class='transport']/s:g[@class='arrow']/s:line").size(), 4u);
  EXPECT_EQ(doc->Texts("//s:text[@class='verdict']").at(0), "replay: STABLE");
}

TEST(PalletSvg, UnstableMarksTheMovedBoxesInRed) {
  const v1::Plan plan = testing::ReadPlanOrDie(kTipping);
  ASSERT_EQ(plan.verification().verdict(), v1::UNSTABLE);
  std::set<int> moved_seq;  // from the report, independent of the renderer
  for (const v1::BoxMotion& m : plan.verification().boxes()) {
    if (m.moved()) moved_seq.insert(plan.placements(m.index()).seq());
  }
  ASSERT_EQ(moved_seq.size(), 3u);
  const int first_seq = plan.placements(plan.verification().first_moved_index()).seq();

  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({Scene(kTipping, kTippingOrder)}));
  ASSERT_NE(doc, nullptr);
  std::set<int> red;
  for (const Attrs& g : doc->Select("//s:g[@data-view='iso']//s:g[contains(@class,'moved')]")) {
    red.insert(std::stoi(g.at("data-seq")));
  }
  EXPECT_EQ(red, moved_seq);
  const auto first = doc->Select("//s:g[@data-view='iso']//s:g[contains(@class,'first-mover')]");
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(std::stoi(first[0].at("data-seq")), first_seq);
  for (const Attrs& t : doc->Select(
           "//s:g[@data-view='iso']//s:g[contains(@class,'moved')]/s:polygon[@class='top']")) {
    EXPECT_EQ(t.at("fill"), "#d61a1a");
  }
  // Displacements: on the boxes (iso) and listed beside.
  char want[32];
  std::snprintf(
      want, sizeof want, "%.1f mm",
      plan.verification().boxes(plan.verification().first_moved_index()).displacement_mm());
  const auto labels = doc->Texts("//s:text[@class='displacement']");
  EXPECT_NE(std::find(labels.begin(), labels.end(), want), labels.end()) << want;
  const auto lines = doc->Texts("//s:text[@class='moved-line']");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("first mover: seq " + std::to_string(first_seq), 0), 0u) << lines[0];
  EXPECT_NE(doc->Texts("//s:text[@class='verdict']").at(0).find("UNSTABLE"), std::string::npos);
  // The red is in the front and side views too; no transport arrows (the
  // test does not run on an UNSTABLE build).
  EXPECT_EQ(doc->Select("//s:g[@data-view='front']/s:rect[@class='box moved']").size(), 3u);
  EXPECT_TRUE(doc->Select("//s:g[@class='transport']").empty());
}

TEST(PalletSvg, SeqNumbersAndColourModes) {
  const PalletScene scene = Scene(kPlan, kOrder);
  RenderOptions seq;
  seq.seq_numbers = true;
  std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({scene}, seq));
  ASSERT_NE(doc, nullptr);
  std::vector<std::string> iso_seq = doc->Texts("//s:g[@data-view='iso']/s:text[@class='seq']");
  std::multiset<std::string> got(iso_seq.begin(), iso_seq.end()), want;
  for (const Placement& p : scene.placements) want.insert(std::to_string(p.seq));
  EXPECT_EQ(got, want);
  EXPECT_EQ(doc->Texts("//s:g[@data-view='layer']/s:text[@class='seq']").size(),
            scene.placements.size());

  RenderOptions order;
  order.colour_by = ColourBy::kLoadingOrder;
  doc = SvgDoc::Parse(Svg({scene}, order));
  ASSERT_NE(doc, nullptr);
  EXPECT_EQ(doc->Select("//s:g[@class='legend']").at(0).at("data-colour-by"), "loading order");
  const auto first =
      doc->Select("//s:g[@data-view='iso']//s:g[@data-seq='1']/s:polygon[@class='top']");
  const auto last =
      doc->Select("//s:g[@data-view='iso']//s:g[@data-seq='" +
                  std::to_string(scene.placements.size()) + "']/s:polygon[@class='top']");
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(first[0].at("fill"), "#440154");
  EXPECT_EQ(last[0].at("fill"), "#fde725");

  RenderOptions weight;
  weight.colour_by = ColourBy::kWeight;
  doc = SvgDoc::Parse(Svg({scene}, weight));
  ASSERT_NE(doc, nullptr);
  // sku 3 weighs 0.50 kg (the lightest), sku 4 0.55 kg (the heaviest).
  const auto light =
      doc->Select("//s:g[@data-view='iso']//s:g[@data-sku='3']/s:polygon[@class='top']");
  const auto heavy =
      doc->Select("//s:g[@data-view='iso']//s:g[@data-sku='4']/s:polygon[@class='top']");
  ASSERT_FALSE(light.empty());
  ASSERT_FALSE(heavy.empty());
  EXPECT_EQ(light[0].at("fill"), "#deebf7");
  EXPECT_EQ(heavy[0].at("fill"), "#08306b");
}

TEST(PalletSvg, SeveralPalletsGiveOnePanelEach) {
  const PalletScene a = Scene(kPlan, kOrder);
  const PalletScene b =
      Scene(kData + "/plans/planner_palDay2R3.plan.json", kData + "/orders/palDay2R3.json");
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({a, b}));
  ASSERT_NE(doc, nullptr);
  const auto panels = doc->Select("//s:g[@class='pallet-panel']");
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_EQ(std::stoul(panels[0].at("data-boxes")), a.placements.size());
  EXPECT_EQ(std::stoul(panels[1].at("data-boxes")), b.placements.size());
  for (size_t i = 0; i < 2; ++i) {
    std::set<std::string> seqs;
    for (const Attrs& g : doc->Select("//s:g[@class='pallet-panel'][" + std::to_string(i + 1) +
                                      "]/s:g[@data-view='iso']//s:g[contains(@class,'box')]")) {
      seqs.insert(g.at("data-seq"));
    }
    EXPECT_EQ(seqs.size(), (i == 0 ? a : b).placements.size());
  }
  EXPECT_EQ(doc->Select("/s:svg").at(0).at("data-pallets"), "2");
  const auto titles = doc->Texts("//s:text[@class='title']");
  ASSERT_EQ(titles.size(), 2u);
  EXPECT_NE(titles[1].find("pallet 2 of 2"), std::string::npos);
}

TEST(TrussSvg, EveryBinFromTheTopAndTheSideWithOverhang) {
  v1::TrussPlan plan;
  ASSERT_TRUE(ReadJsonFile(kData + "/render/saw-04.truss-plan.json", &plan).ok());
  absl::StatusOr<TrussScene> scene = TrussSceneFromProto(plan);
  ASSERT_TRUE(scene.ok()) << scene.status();
  absl::StatusOr<std::string> svg = RenderTruss(*scene, Format::kSvg);
  ASSERT_TRUE(svg.ok());
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(*svg);
  ASSERT_NE(doc, nullptr);
  ASSERT_EQ(doc->Select("//s:g[@class='bin-panel']").size(), static_cast<size_t>(plan.bins_size()));
  const double L = plan.bin_length_mm(), W = plan.bin_width_mm();
  int overhanging = 0;
  for (int b = 0; b < plan.bins_size(); ++b) {
    const std::string bin = "[@data-bin='" + std::to_string(b) + "']";
    const auto top = doc->Select("//s:g[@data-view='bin-top']" + bin);
    ASSERT_EQ(top.size(), 1u);
    const auto outline =
        doc->Select("//s:g[@data-view='bin-top']" + bin + "/s:rect[@class='outline']");
    ASSERT_EQ(outline.size(), 1u);
    EXPECT_NEAR(D(outline[0], "width"), L * D(top[0], "data-px-per-mm"), 0.11);
    EXPECT_NEAR(D(outline[0], "height"), W * D(top[0], "data-px-per-mm"), 0.11);
    EXPECT_EQ(doc->Select("//s:g[@data-view='bin-side']" + bin).size(), 2u);  // both halves
    int parts = 0;
    for (const v1::TrussPartPlacement& p : plan.parts()) {
      if (p.bin() != b) continue;
      ++parts;
      const bool over = p.x_mm() < 0 || p.x_mm() + p.size_x_mm() > L;
      overhanging += over;
      const std::string part = "[@data-part='" + p.part_id() + "']";
      EXPECT_EQ(
          doc->Select("//s:g[@data-view='bin-top']" + bin + "//s:rect[@class='overhang']" + part)
              .empty(),
          !over)
          << p.part_id();
      EXPECT_EQ(doc->Select("//s:g[@data-view='bin-top']" + bin +
                            "//s:line[@class='inside-limit']" + part)
                    .empty(),
                !over)
          << p.part_id();
    }
    EXPECT_EQ(
        doc->Select("//s:g[@data-view='bin-top']" + bin + "/s:g[contains(@class,'part')]").size(),
        static_cast<size_t>(parts));
  }
  EXPECT_GT(overhanging, 0);
  // The 2/3-inside line of a part lies inside the bin (the placer keeps the rule).
  for (const Attrs& l :
       doc->Select("//s:g[@data-view='bin-top'][@data-bin='0']//s:line[@class='inside-limit']")) {
    const auto o =
        doc->Select("//s:g[@data-view='bin-top'][@data-bin='0']/s:rect[@class='outline']").at(0);
    EXPECT_GE(D(l, "x1"), D(o, "x") - 1.0);
    EXPECT_LE(D(l, "x1"), D(o, "x") + D(o, "width") + 1.0);
  }
}

TEST(Png, IsTheSvgDrawnByLibrsvgWithTheSkuColours) {
  const PalletScene scene = Scene(kPlan, kOrder);
  absl::StatusOr<std::string> png = RenderPallets({scene}, Format::kPng);
  ASSERT_TRUE(png.ok()) << png.status();
  const testing::Image image = testing::DecodePng(*png);
  ASSERT_TRUE(image.ok());
  const std::unique_ptr<SvgDoc> doc = SvgDoc::Parse(Svg({scene}));
  ASSERT_NE(doc, nullptr);
  const Attrs svg = doc->Select("/s:svg").at(0);
  EXPECT_EQ(image.width, std::stoi(svg.at("width")));
  EXPECT_EQ(image.height, std::stoi(svg.at("height")));
  EXPECT_GT(testing::CountColour(image, 0xffffff, 0),
            image.width * image.height / 10);  // background
  for (const Attrs& e : doc->Select("//s:g[@class='legend-entry']")) {
    EXPECT_GT(testing::CountColour(image, ParseHex(e.at("data-colour"))), 200)
        << e.at("data-label");
  }
  // The UNSTABLE red is drawn as well.
  absl::StatusOr<std::string> red = RenderPallets({Scene(kTipping, kTippingOrder)}, Format::kPng);
  ASSERT_TRUE(red.ok());
  EXPECT_GT(testing::CountColour(testing::DecodePng(*red), 0xd61a1a), 200);
}

TEST(Html, IsOneOfflineFileWithThreeJsAndTheScene) {
  const PalletScene scene = Scene(kPlan, kOrder);
  absl::StatusOr<std::string> html = RenderPallets({scene}, Format::kHtml);
  ASSERT_TRUE(html.ok());
  EXPECT_NE(html->find("REVISION=\"111\""), std::string::npos);  // three.js inlined
  EXPECT_NE(html->find("THREE.OrbitControls"), std::string::npos);
  EXPECT_EQ(html->find("<script src"), std::string::npos);
  EXPECT_EQ(html->find("<link"), std::string::npos);
  const std::string open = "<script id=\"palletplan-scene\" type=\"application/json\">";
  const size_t at = html->find(open);
  ASSERT_NE(at, std::string::npos);
  const size_t end = html->find("</script>", at);
  const nlohmann::json data =
      nlohmann::json::parse(html->substr(at + open.size(), end - at - open.size()));
  ASSERT_EQ(data["panels"].size(), 1u);
  EXPECT_EQ(data["panels"][0]["boxes"].size(), scene.placements.size());
  EXPECT_EQ(data["panels"][0]["boxes"][0]["approach"], "FRONT_RIGHT");
}

TEST(FromProto, NamesTheFieldItCannotDraw) {
  v1::Plan plan = testing::ReadPlanOrDie(kPlan);
  plan.mutable_placements(3)->set_size_y_mm(0);
  absl::StatusOr<PalletScene> s = PalletSceneFromProto(plan);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.status().message().find("placements[3].size_y_mm"), std::string::npos) << s.status();

  plan = testing::ReadPlanOrDie(kPlan);
  plan.mutable_verification()->mutable_boxes(2)->set_index(999);
  s = PalletSceneFromProto(plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("verification.boxes[2].index"), std::string::npos)
      << s.status();

  plan = testing::ReadPlanOrDie(kPlan);
  plan.clear_pallet();
  s = PalletSceneFromProto(plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("pallet.length_mm"), std::string::npos) << s.status();
  // The order's pallet stands in for a plan without one.
  const v1::PlanPalletRequest order = testing::ReadOrderOrDie(kOrder);
  s = PalletSceneFromProto(plan, &order);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->pallet.length_mm, static_cast<int64_t>(order.pallet().length_mm()));
}

TEST(FromProto, SortsBySeqAndTakesMassesFromTheOrder) {
  v1::Plan plan = testing::ReadPlanOrDie(kPlan);
  // A foreign plan: reversed list, no masses, no report.
  v1::Plan foreign;
  *foreign.mutable_pallet() = plan.pallet();
  for (int i = plan.placements_size() - 1; i >= 0; --i) {
    v1::Placement* p = foreign.add_placements();
    *p = plan.placements(i);
    p->set_weight_kg(0);
  }
  const v1::PlanPalletRequest order = testing::ReadOrderOrDie(kOrder);
  absl::StatusOr<PalletScene> s = PalletSceneFromProto(foreign, &order);
  ASSERT_TRUE(s.ok()) << s.status();
  for (size_t i = 0; i < s->placements.size(); ++i)
    EXPECT_EQ(s->placements[i].seq, static_cast<int>(i) + 1);
  EXPECT_EQ(s->placements[0].weight_g, s->placements[0].sku == "3" ? 500 : 550);
  EXPECT_FALSE(s->replay.has_value());
  EXPECT_EQ(s->case_types.size(), 2u);
}

TEST(Format, ComesFromTheExtension) {
  EXPECT_EQ(*FormatFromPath("a/b.SVG"), Format::kSvg);
  EXPECT_EQ(*FormatFromPath("x.png"), Format::kPng);
  EXPECT_EQ(*FormatFromPath("x.htm"), Format::kHtml);
  const absl::StatusOr<Format> bad = FormatFromPath("dir.v2/plan", "--render");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("--render"), std::string::npos);
  EXPECT_FALSE(RenderPallets({}, Format::kSvg).ok());
}

}  // namespace
}  // namespace palletplan::render
