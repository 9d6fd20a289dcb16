// The truss SVG: per bin a top view and a side view of each half, with the
// parts' overhang past the open ends and the min-inside line (render.h).
// Views are <g class="view" data-view="bin-top|bin-side"> with data-bin,
// data-px-per-mm and an outline of the bin (class "outline"); parts are
// <rect class="part"> with data-part.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "render/colours.h"
#include "render/panels.h"
#include "render/svg.h"

namespace palletplan::render {
namespace {

constexpr double kMargin = 16, kGap = 24;
constexpr char kStroke[] = "#333333";
constexpr char kEndRed[] = "#c0392b";
constexpr char kInsideLine[] = "#5a0000";

struct BinGeometry {
  double s = 1;               // px per mm along x and y
  double xmin = 0, xmax = 0;  // drawn x range, mm (bin plus overhang)
  double ox = 0;
  double X(double x) const { return ox + (x - xmin) * s; }
};

bool IsFirstMover(const TrussBinScene& bin, const TrussPartScene& p) {
  return !bin.first_moved_part.empty() && bin.first_moved_part == p.part_id;
}

std::string PartName(const TrussPartScene& p) { return p.label.empty() ? p.part_id : p.label; }

std::string PartTitle(const TrussScene& t, const TrussPartScene& p) {
  return PartName(p) + " (" + p.part_id + "), " + truss::PartRoleName(p.role) + ", " +
         truss::PartSideName(p.side) + ", seq " + std::to_string(p.seq) + ", layer " +
         std::to_string(p.layer) + ", " + Num(p.box.size_x) + " x " + Num(p.box.size_y) + " x " +
         Num(p.box.size_z) + " mm" +
         (p.box.x < 0 || p.box.max_x() > t.bin_length_mm ? ", overhangs" : "");
}

// Overhang hatches and the min-inside line of part `p` drawn from a0 to a1
// across (px, y0..y1 in px).
void DrawOverhang(SvgWriter& w, const TrussScene& t, const BinGeometry& g, const TrussPartScene& p,
                  double y0, double y1) {
  const double L = t.bin_length_mm, len = p.box.size_x;
  auto hatch = [&](double a, double b) {
    w.Empty("rect", {{"class", "overhang"},
                     {"data-part", p.part_id},
                     {"x", Num(g.X(a))},
                     {"y", Num(y0)},
                     {"width", Num((b - a) * g.s)},
                     {"height", Num(y1 - y0)},
                     {"fill", "url(#overhang-hatch)"},
                     {"stroke", "none"}});
  };
  auto inside_line = [&](double x) {
    w.Empty("line", {{"class", "inside-limit"},
                     {"data-part", p.part_id},
                     {"x1", Num(g.X(x))},
                     {"y1", Num(y0 - 2)},
                     {"x2", Num(g.X(x))},
                     {"y2", Num(y1 + 2)},
                     {"stroke", kInsideLine},
                     {"stroke-width", "1.6"}});
  };
  if (p.box.x < 0) {
    hatch(p.box.x, std::min<double>(0, p.box.max_x()));
    // The rule holds when the bin end x = 0 is at or left of this line.
    inside_line(p.box.max_x() - t.min_inside_fraction * len);
  }
  if (p.box.max_x() > L) {
    hatch(std::max<double>(L, p.box.x), p.box.max_x());
    inside_line(p.box.x + t.min_inside_fraction * len);
  }
}

// Opens part `p`'s <g class="part"> (closed by the caller) with its title,
// its rect from px y0 (top) to y1 and its overhang; the first mover in red.
void OpenPart(SvgWriter& w, const TrussScene& t, const TrussBinScene& bin, const BinGeometry& g,
              const TrussPartScene& p, double y0, double y1) {
  const bool first = IsFirstMover(bin, p);
  w.Open("g", {{"class", first ? "part moved first-mover" : "part"}, {"data-part", p.part_id}});
  w.Title(PartTitle(t, p));
  w.Empty("rect", {{"x", Num(g.X(p.box.x))},
                   {"y", Num(y0)},
                   {"width", Num(p.box.size_x * g.s)},
                   {"height", Num(y1 - y0)},
                   {"fill", first ? kMovedRed.Hex() : TrussRoleColour(p.role, p.layer).Hex()},
                   {"stroke", first ? "#000000" : kStroke},
                   {"stroke-width", first ? "2" : "0.7"}});
  DrawOverhang(w, t, g, p, y0, y1);
}

double DrawBinTop(SvgWriter& w, const TrussScene& t, const TrussBinScene& bin, const BinGeometry& g,
                  const RenderOptions& options, double oy) {
  const double L = t.bin_length_mm, W = t.bin_width_mm, s = g.s;
  const double title_h = 16;
  oy += title_h;
  auto Y = [&](double y) { return oy + (W - y) * s; };
  w.Open("g", {{"class", "view"},
               {"data-view", "bin-top"},
               {"data-bin", std::to_string(bin.bin)},
               {"data-px-per-mm", std::to_string(s)},
               {"data-length-mm", std::to_string(t.bin_length_mm)},
               {"data-width-mm", std::to_string(t.bin_width_mm)}});
  w.Text(g.ox, oy - 5, "top view (x along the bin, left half y >= W/2 at the top)",
         {{"font-size", "11"}, {"font-weight", "bold"}});
  w.Empty("rect", {{"class", "outline"},
                   {"x", Num(g.X(0))},
                   {"y", Num(Y(W))},
                   {"width", Num(L * s)},
                   {"height", Num(W * s)},
                   {"fill", "#f3efe4"},
                   {"stroke", "#666666"}});
  for (double y : {0.0, W}) {  // side walls
    w.Empty("line", {{"class", "wall"},
                     {"x1", Num(g.X(0))},
                     {"y1", Num(Y(y))},
                     {"x2", Num(g.X(L))},
                     {"y2", Num(Y(y))},
                     {"stroke", "#555555"},
                     {"stroke-width", "4"}});
  }
  w.Empty("line", {{"class", "half"},
                   {"x1", Num(g.X(g.xmin))},
                   {"y1", Num(Y(W / 2))},
                   {"x2", Num(g.X(g.xmax))},
                   {"y2", Num(Y(W / 2))},
                   {"stroke", "#0066cc"},
                   {"stroke-dasharray", "6,4"}});
  std::vector<const TrussPartScene*> parts;
  for (const TrussPartScene& p : bin.parts) parts.push_back(&p);
  std::stable_sort(parts.begin(), parts.end(),
                   [](auto* a, auto* b) { return a->box.max_z() < b->box.max_z(); });
  for (const TrussPartScene* p : parts) {
    const double y0 = Y(p->box.max_y()), y1 = Y(p->box.y);
    OpenPart(w, t, bin, g, *p, y0, y1);
    std::string text = PartName(*p);
    if (options.seq_numbers) text += " #" + std::to_string(p->seq);
    if (text.size() * 5.5 < p->box.size_x * s && y1 - y0 > 8) {
      w.Text(g.X(p->box.x + p->box.size_x / 2.0), (y0 + y1) / 2 + 3.5, text,
             {{"class", "part-label"}, {"font-size", "9"}, {"text-anchor", "middle"}});
    }
    w.Close("g");
  }
  for (double x : {0.0, L}) {  // open ends
    w.Empty("line", {{"class", "open-end"},
                     {"x1", Num(g.X(x))},
                     {"y1", Num(Y(W) - 8)},
                     {"x2", Num(g.X(x))},
                     {"y2", Num(Y(0) + 8)},
                     {"stroke", kEndRed},
                     {"stroke-dasharray", "4,3"}});
  }
  w.Text(g.X(0), Y(0) + 20, "x = 0 (open)",
         {{"font-size", "10"}, {"text-anchor", "middle"}, {"fill", kEndRed}});
  w.Text(g.X(L), Y(0) + 20, "x = L = " + Num(L) + " mm (open)",
         {{"font-size", "10"}, {"text-anchor", "middle"}, {"fill", kEndRed}});
  w.Text(g.X(g.xmax) + 6, Y(W * 0.75) + 4, "LEFT", {{"font-size", "10"}, {"fill", "#0066cc"}});
  w.Text(g.X(g.xmax) + 6, Y(W * 0.25) + 4, "RIGHT", {{"font-size", "10"}, {"fill", "#0066cc"}});
  w.Close("g");
  return title_h + W * s + 26;
}

// A side view of one half, seen from y < 0 (x to the right, z up), z drawn
// `exaggeration` times the x scale.
double DrawBinSide(SvgWriter& w, const TrussScene& t, const TrussBinScene& bin,
                   const BinGeometry& g, truss::PartSide half, double zmax, double exaggeration,
                   double oy) {
  const double L = t.bin_length_mm, sz = g.s * exaggeration;
  const double title_h = 16;
  oy += title_h;
  auto Y = [&](double z) { return oy + (zmax - z) * sz; };
  w.Open("g", {{"class", "view"},
               {"data-view", "bin-side"},
               {"data-half", truss::PartSideName(half)},
               {"data-bin", std::to_string(bin.bin)},
               {"data-px-per-mm", std::to_string(g.s)},
               {"data-z-px-per-mm", std::to_string(sz)},
               {"data-length-mm", std::to_string(t.bin_length_mm)}});
  w.Text(g.ox, oy - 5,
         std::string("side view, ") + truss::PartSideName(half) +
             " half, seen from y < 0 (z drawn " + Num(exaggeration) + "x)",
         {{"font-size", "11"}, {"font-weight", "bold"}});
  w.Empty("rect", {{"class", "outline"},
                   {"x", Num(g.X(0))},
                   {"y", Num(Y(zmax))},
                   {"width", Num(L * g.s)},
                   {"height", Num(zmax * sz)},
                   {"fill", "none"},
                   {"stroke", "#bbbbbb"}});
  w.Empty("line", {{"class", "floor"},
                   {"x1", Num(g.X(0))},
                   {"y1", Num(Y(0) + 2)},
                   {"x2", Num(g.X(L))},
                   {"y2", Num(Y(0) + 2)},
                   {"stroke", "#555555"},
                   {"stroke-width", "4"}});
  std::vector<const TrussPartScene*> parts;
  for (const TrussPartScene& p : bin.parts) {
    if (p.side == half) parts.push_back(&p);
  }
  std::stable_sort(parts.begin(), parts.end(),
                   [](auto* a, auto* b) { return a->box.y > b->box.y; });  // far (large y) first
  for (const TrussPartScene* p : parts) {
    OpenPart(w, t, bin, g, *p, Y(p->box.max_z()), Y(p->box.z));
    w.Close("g");
  }
  for (double x : {0.0, L}) {
    w.Empty("line", {{"class", "open-end"},
                     {"x1", Num(g.X(x))},
                     {"y1", Num(Y(zmax) - 4)},
                     {"x2", Num(g.X(x))},
                     {"y2", Num(Y(0) + 6)},
                     {"stroke", kEndRed},
                     {"stroke-dasharray", "4,3"}});
  }
  w.Close("g");
  return title_h + zmax * sz + 14;
}

double DrawBin(SvgWriter& w, const TrussScene& t, const TrussBinScene& bin,
               const RenderOptions& options, double ox, double oy, double* width) {
  BinGeometry g;
  g.xmin = 0;
  g.xmax = t.bin_length_mm;
  double zmax = 1;
  for (const TrussPartScene& p : bin.parts) {
    g.xmin = std::min<double>(g.xmin, p.box.x);
    g.xmax = std::max<double>(g.xmax, p.box.max_x());
    zmax = std::max<double>(zmax, p.box.max_z());
  }
  g.s = 1.6 * options.iso_width_px / (g.xmax - g.xmin);
  g.ox = ox;
  *width = std::max(*width, (g.xmax - g.xmin) * g.s + 50);
  w.Open("g", {{"class", "bin-panel"},
               {"data-bin", std::to_string(bin.bin)},
               {"data-parts", std::to_string(bin.parts.size())},
               {"data-verdict", VerdictName(bin.verdict)}});
  std::string head = "bin " + std::to_string(bin.bin) + " (slot " + std::to_string(bin.slot) +
                     ", truss " + bin.truss_id + "): " + std::to_string(bin.parts.size()) +
                     " parts" + (bin.complete ? ", complete" : ", not complete") + ", " +
                     VerdictName(bin.verdict);
  if (!bin.reason.empty()) head += " (" + bin.reason + ")";
  w.Text(ox, oy + 14, head,
         {{"class", "verdict"},
          {"font-size", "13"},
          {"font-weight", "bold"},
          {"fill", bin.verdict == Verdict::kUnstable ? kEndRed : "#111111"}});
  double y = oy + 20;
  if (!bin.first_moved_part.empty()) {
    w.Text(ox, y + 12,
           "first mover (red): " + bin.first_moved_part + "; largest displacement in the bin " +
               Num(bin.max_displacement_mm) + " mm",
           {{"class", "moved-line"}, {"font-size", "11"}, {"fill", kEndRed}});
    y += 16;
  }
  y += DrawBinTop(w, t, bin, g, options, y);
  const double exaggeration = std::max(1.0, std::round(70 / (zmax * g.s)));
  for (truss::PartSide half : {truss::PartSide::kLeft, truss::PartSide::kRight}) {
    y += DrawBinSide(w, t, bin, g, half, zmax, exaggeration, y);
  }
  w.Close("g");
  return y - oy;
}

}  // namespace

std::string TrussSvg(const TrussScene& t, const RenderOptions& options) {
  SvgWriter body;
  double y = kMargin, width = 600;
  body.Text(kMargin, y + 16,
            (t.title.empty() ? std::string("truss plan") : t.title) + ": " +
                std::to_string(t.bins.size()) + " bins of " + Num(t.bin_length_mm) + " x " +
                Num(t.bin_width_mm) + " mm",
            {{"class", "title"}, {"font-size", "16"}, {"font-weight", "bold"}});
  y += 26;
  // Legend: roles, then the marks.
  static constexpr truss::PartRole kRoles[] = {
      truss::PartRole::kTopChord, truss::PartRole::kBottomChord, truss::PartRole::kWebMiddle,
      truss::PartRole::kWebSide};
  body.Open("g", {{"class", "legend"}, {"font-size", "11"}});
  double x = kMargin;
  for (truss::PartRole role : kRoles) {
    const std::string name = truss::PartRoleName(role);
    body.Open("g", {{"class", "legend-entry"},
                    {"data-label", name},
                    {"data-colour", TrussRoleColour(role, 1).Hex()}});
    body.Empty("rect", {{"x", Num(x)},
                        {"y", Num(y)},
                        {"width", "14"},
                        {"height", "10"},
                        {"fill", TrussRoleColour(role, 1).Hex()},
                        {"stroke", kStroke}});
    body.Text(x + 18, y + 9, name);
    body.Close("g");
    x += 34 + name.size() * 7.5;
  }
  body.Text(kMargin, y + 26,
            "paler = higher layer; hatched = overhang past an open end; red = first mover",
            {{"fill", "#444444"}});
  body.Text(
      kMargin, y + 41,
      "dark line across a part = where " + Num(100 * t.min_inside_fraction) +
          " % of its length is reached from its inner end (inside the bin when the rule holds)",
      {{"fill", "#444444"}});
  body.Close("g");
  y += 58;
  for (const TrussBinScene& bin : t.bins) {
    y += DrawBin(body, t, bin, options, kMargin, y, &width) + kGap;
  }
  const double w = std::ceil(width + 2 * kMargin), h = std::ceil(y);
  return SvgDocument(
      body.str(), w, h, kFontFamily, {"data-bins", std::to_string(t.bins.size())},
      "<defs><pattern id=\"overhang-hatch\" width=\"6\" height=\"6\" "
      "patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#ffffff\" "
      "fill-opacity=\"0.35\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#000000\" "
      "stroke-width=\"1.4\"/></pattern></defs>\n");
}

}  // namespace palletplan::render
