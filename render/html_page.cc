#include "render/html_page.h"

#include <string>

#include "nlohmann/json.hpp"
#include "render/assets.h"
#include "render/colours.h"
#include "render/panels.h"
#include "render/support.h"
#include "render/svg.h"

namespace palletplan::render {
namespace {

using nlohmann::json;

// `script` safe inside <script>...</script>: "</script" and "<!--" would
// end or confuse the element; "<\/" and "<\!--" mean the same in JS strings
// and regular expressions (and the files checked in here contain neither).
std::string ScriptSafe(std::string_view script) {
  std::string out;
  out.reserve(script.size());
  for (size_t i = 0; i < script.size(); ++i) {
    if (script[i] == '<' &&
        (script.compare(i, 8, "</script") == 0 || script.compare(i, 4, "<!--") == 0)) {
      out += "<\\";  // the next character follows as it is
      continue;
    }
    out += script[i];
  }
  return out;
}

json LegendJson(const std::vector<LegendEntry>& legend) {
  json out = json::array();
  for (const LegendEntry& e : legend) {
    out.push_back(
        {{"label", e.label}, {"detail", e.detail}, {"colour", e.colour.Hex()}, {"count", e.count}});
  }
  return out;
}

// One box of the page's scene (page.js reads these keys).
json BoxJson(int seq, const std::string& sku, const Box& b, const Rgb& colour,
             const std::string& approach, bool moved, double displacement_mm,
             const std::string& info) {
  return {{"seq", seq},
          {"sku", sku},
          {"x", b.x},
          {"y", b.y},
          {"z", b.z},
          {"sx", b.size_x},
          {"sy", b.size_y},
          {"sz", b.size_z},
          {"colour", colour.Hex()},
          {"approach", approach},
          {"moved", moved},
          {"displacement_mm", displacement_mm},
          {"info", info}};
}

json PalletPanel(const PalletScene& sc, int index, int count, const RenderOptions& options) {
  const Colouring colours = ColourPallet(sc, options.colour_by);
  const std::vector<Support> support = ComputeSupport(sc.placements);
  json boxes = json::array();
  for (size_t i = 0; i < sc.placements.size(); ++i) {
    const Placement& p = sc.placements[i];
    const ReplayMarks::Motion* m =
        sc.replay && i < sc.replay->boxes.size() ? &sc.replay->boxes[i] : nullptr;
    const bool moved =
        (m && m->moved) || (sc.replay && sc.replay->first_moved == static_cast<int>(i));
    boxes.push_back(BoxJson(p.seq, p.sku, p.box, colours.box[i], ApproachSideName(p.approach),
                            moved, m ? m->displacement_mm : 0.0,
                            DescribeBox(sc, static_cast<int>(i), SupportText(support[i]))));
  }
  json transport = json::array();
  if (sc.replay) {
    for (const ReplayMarks::Transport& t : sc.replay->transport) {
      transport.push_back({{"direction", t.direction}, {"held_g", t.held_g}, {"reason", t.reason}});
    }
  }
  std::string title = sc.title.empty() ? "pallet" : sc.title;
  if (count > 1)
    title += " (pallet " + std::to_string(index + 1) + " of " + std::to_string(count) + ")";
  return {{"title", title},
          {"subtitle", "deck " + Num(sc.pallet.length_mm) + " x " + Num(sc.pallet.width_mm) +
                           " mm, height limit " + Num(sc.pallet.max_load_height_mm) + " mm, " +
                           std::to_string(sc.placements.size()) + " boxes" +
                           (sc.robot ? std::string(", robot ") + RobotModelName(*sc.robot) : "")},
          {"length", sc.pallet.length_mm},
          {"width", sc.pallet.width_mm},
          {"height_limit", sc.pallet.max_load_height_mm},
          {"deck", DeckMm(sc.pallet)},
          {"robot", sc.robot ? RobotModelName(*sc.robot) : ""},
          {"verdict", sc.replay ? VerdictName(sc.replay->verdict) : ""},
          {"reason", sc.replay ? sc.replay->reason : ""},
          {"first_moved", sc.replay ? sc.replay->first_moved : -1},
          {"transport", transport},
          {"colour_by", colours.title},
          {"legend", LegendJson(colours.legend)},
          {"boxes", boxes}};
}

json TrussPanel(const TrussScene& t, const TrussBinScene& bin) {
  json boxes = json::array();
  int first = -1;
  for (size_t i = 0; i < bin.parts.size(); ++i) {
    const TrussPartScene& p = bin.parts[i];
    const bool moved = !bin.first_moved_part.empty() && p.part_id == bin.first_moved_part;
    if (moved) first = static_cast<int>(i);
    const std::string name = p.label.empty() ? p.part_id : p.label;
    boxes.push_back(
        BoxJson(p.seq, name, p.box, moved ? kMovedRed : TrussRoleColour(p.role, p.layer), "", moved,
                moved ? bin.max_displacement_mm : 0.0,
                name + " (" + p.part_id + "), seq " + std::to_string(p.seq) + ", " +
                    truss::PartRoleName(p.role) + ", " + truss::PartSideName(p.side) +
                    " half, layer " + std::to_string(p.layer) +
                    (p.box.x < 0 || p.box.max_x() > t.bin_length_mm ? ", overhangs" : "")));
  }
  json legend = json::array();
  for (truss::PartRole role : {truss::PartRole::kTopChord, truss::PartRole::kBottomChord,
                               truss::PartRole::kWebMiddle, truss::PartRole::kWebSide}) {
    legend.push_back({{"label", truss::PartRoleName(role)},
                      {"detail", ""},
                      {"colour", TrussRoleColour(role, 1).Hex()},
                      {"count", 0}});
  }
  return {{"title", "bin " + std::to_string(bin.bin) + ", truss " + bin.truss_id},
          {"subtitle", "bin " + Num(t.bin_length_mm) + " x " + Num(t.bin_width_mm) + " mm, " +
                           std::to_string(bin.parts.size()) +
                           " parts, open ends at x = 0 and x = " + Num(t.bin_length_mm)},
          {"length", t.bin_length_mm},
          {"width", t.bin_width_mm},
          {"height_limit", 0},
          {"deck", 0},
          {"robot", ""},
          {"verdict", VerdictName(bin.verdict)},
          {"reason", bin.reason},
          {"first_moved", first},
          {"transport", json::array()},
          {"colour_by", "role"},
          {"legend", legend},
          {"boxes", boxes}};
}

std::string Page(const std::string& title, const json& scene) {
  std::string data = scene.dump();
  // '<' only occurs inside JSON strings, where \u003c means the same.
  for (size_t at = data.find('<'); at != std::string::npos; at = data.find('<', at)) {
    data.replace(at, 1, "\\u003c");
  }
  std::string html;
  html.reserve(assets::ThreeJs().size() + assets::OrbitControlsJs().size() + data.size() + 65536);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  html += XmlEscape(title);
  html += "</title>\n<meta name=\"generator\" content=\"palletctl render (three.js r" +
          ThreeJsRevision() + " from Debian libjs-three)\">\n<style>\n";
  html += assets::PageCss();
  html +=
      "</style>\n</head>\n<body data-ready=\"0\">\n<div id=\"view\"></div>\n<div "
      "id=\"labels\"></div>\n"
      "<div id=\"hud\"><h1 id=\"title\"></h1><div class=\"sub\" id=\"sub\"></div><div "
      "id=\"tabs\"></div>"
      "<div id=\"verdict\"></div><div id=\"stepline\"><button id=\"play\">play</button>"
      "<input id=\"step\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" "
      "title=\"boxes placed, in loading order\"><span id=\"steplabel\"></span></div>"
      "<div id=\"info\"></div><div id=\"legend\"></div>"
      "<div class=\"sub\">Drag to orbit, wheel to zoom, right-drag to pan; the slider steps "
      "through the loading order.</div></div>\n<div id=\"message\"></div>\n"
      "<script id=\"palletplan-scene\" type=\"application/json\">";
  html += data;
  html += "</script>\n<script>\n";
  html += ScriptSafe(assets::ThreeJs());
  html += "\n</script>\n<script>\n";
  html += ScriptSafe(assets::OrbitControlsJs());
  html += "\n</script>\n<script>\n";
  html += ScriptSafe(assets::PageJs());
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace

std::string ThreeJsRevision() {
  const std::string_view js = assets::ThreeJs();
  const std::string_view key = "REVISION=\"";
  const size_t at = js.find(key);
  if (at == std::string_view::npos) return "unknown";
  const size_t end = js.find('"', at + key.size());
  return std::string(js.substr(at + key.size(), end - at - key.size()));
}

std::string PalletsHtml(const std::vector<PalletScene>& pallets, const RenderOptions& options) {
  json panels = json::array();
  for (size_t i = 0; i < pallets.size(); ++i) {
    panels.push_back(
        PalletPanel(pallets[i], static_cast<int>(i), static_cast<int>(pallets.size()), options));
  }
  const std::string title = pallets.size() == 1 && !pallets[0].title.empty()
                                ? pallets[0].title
                                : std::to_string(pallets.size()) + " pallets";
  return Page(title, {{"kind", "pallets"}, {"panels", panels}});
}

std::string TrussHtml(const TrussScene& truss, const RenderOptions& options) {
  (void)options;
  json panels = json::array();
  for (const TrussBinScene& bin : truss.bins) panels.push_back(TrussPanel(truss, bin));
  return Page(truss.title.empty() ? "truss plan" : truss.title,
              {{"kind", "truss"}, {"panels", panels}});
}

}  // namespace palletplan::render
