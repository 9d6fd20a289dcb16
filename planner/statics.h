// Statics of a box resting on others, shared by the planners and the
// independent checker: the support polygon (convex hull of the contact
// rectangles), the rules that decide whether a centre of mass stands over it,
// and the load path that passes weight down through the boxes below.
//
// Units: millimetres for positions, grams for weights (loads are doubles:
// shares of a weight split by contact area).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "planner/geometry.h"

namespace palletplan {

struct Point2 {
  double x = 0, y = 0;
};

// Convex hull of `pts`, counter-clockwise, without collinear points
// (Andrew's monotone chain). Fewer than 3 points come back sorted.
std::vector<Point2> ConvexHull(std::vector<Point2> pts);

// Signed distance of `p` from the boundary of the convex polygon `hull`
// (counter-clockwise): positive inside, negative outside. -1 when the hull
// has fewer than 3 points (no area: nothing stands on it).
double DepthInside(std::span<const Point2> hull, const Point2& p);

// The convex hull of the corners of the contact rectangles (footprints;
// their z is ignored).
std::vector<Point2> SupportPolygon(std::span<const Box> contacts);

// How a planner decides that a box stands on what is under it.
enum class SupportRule {
  // Static stability: the centre of mass (with everything the box carries)
  // lies inside the convex hull of the contact area, at least the margin
  // fraction of the box's shorter side from its edge. A box whose whole base
  // is in contact always stands. Bridges over gaps are allowed.
  kStatics = 0,
  // Contact in all four quadrants around the centre of mass, the margin
  // fraction of each side away from it (the Schuster planner's rule).
  kQuadrants = 1,
  // Schuster et al. §III-C: two opposite edges of the base supported, and
  // the quadrant rule for the centre of mass.
  kOppositeEdges = 2,
};

const char* SupportRuleName(SupportRule r);  // "STATICS", "QUADRANTS", "OPPOSITE_EDGES"

// Whether `box` (its footprint) with its centre of mass at `com` stands on
// the `contacts` (the rectangles of its base that touch a support, each
// inside the footprint) under `rule`, with `margin_fraction` as above.
// Empty contacts never stand.
bool StandsOn(SupportRule rule, const Box& box, std::span<const Box> contacts, const Point2& com,
              double margin_fraction);

// kStatics for a box whose base is not all in contact, given its support
// polygon (SupportPolygon of the contacts): a planner that checks one box
// many times keeps the polygon instead of the contacts.
bool CentreOverPolygon(std::span<const Point2> polygon, const Box& box, const Point2& com,
                       double margin_fraction);

// What a box stands on: a box (index into the stack) or the deck.
struct Support {
  static constexpr int32_t kDeck = -1;
  int32_t index = kDeck;
  int64_t area_mm2 = 0;  // contact area with the base
};

// A load increment: weight (g) and its moment about the origin (g·mm).
struct Load {
  double g = 0, mx = 0, my = 0;
};

// The load path (Schuster §III-C: "weight is uniformly distributed over the
// area supporting a package"). A load of `weight_g` acting at the centre of
// `footprint`, put on `supports`, is passed down: each box passes what it
// receives to its own supporters in proportion to contact area, each share
// applied at the contact's centroid moved by the offset of the load's point
// from the area-weighted centroid of all contacts, kept inside its contact
// rectangle (on a single support the share so presses exactly where the load
// acts). `box(k)` and `supports(k)` describe box k of the stack; supporters
// always have lower indices than the boxes on them. Calls fn(k, Load) once
// per box reached, highest index first, with everything it receives from
// this load; stops early and returns false when fn returns false. Boxes for
// which `opaque(k)` is true receive their load (fn is called) but do not pass
// it on (a caller that knows nothing below can fail uses this to cut the
// walk short).
template <typename BoxFn, typename SupportsFn, typename OpaqueFn, typename Fn>
bool WalkLoad(double weight_g, const Box& footprint, std::span<const Support> supports,
              BoxFn&& box, SupportsFn&& supports_of, OpaqueFn&& opaque, Fn&& fn) {
  // Boxes waiting for their load, by ascending index (the highest is taken
  // next): a flat vector, reused, since a walk reaches few boxes.
  thread_local std::vector<std::pair<int32_t, Load>> pending;
  pending.clear();
  auto contact = [&](const Box& upper, const Support& s) {
    return s.index == Support::kDeck ? upper : FootprintIntersection(upper, box(s.index));
  };
  auto spread = [&](double g, double px, double py, const Box& upper,
                    std::span<const Support> under) {
    int64_t total = 0;
    double ax = 0, ay = 0;
    for (const Support& s : under) {
      const Box c = contact(upper, s);
      total += s.area_mm2;
      ax += s.area_mm2 * (c.x + c.size_x / 2.0);
      ay += s.area_mm2 * (c.y + c.size_y / 2.0);
    }
    if (total == 0) return;
    const double dx = px - ax / total, dy = py - ay / total;
    for (const Support& s : under) {
      if (s.index == Support::kDeck) continue;
      const Box c = contact(upper, s);
      const double cx = std::clamp(c.x + c.size_x / 2.0 + dx, static_cast<double>(c.x),
                                   static_cast<double>(c.max_x()));
      const double cy = std::clamp(c.y + c.size_y / 2.0 + dy, static_cast<double>(c.y),
                                   static_cast<double>(c.max_y()));
      const double share = g * s.area_mm2 / total;
      auto it = std::lower_bound(pending.begin(), pending.end(), s.index,
                                 [](const auto& e, int32_t k) { return e.first < k; });
      if (it == pending.end() || it->first != s.index) it = pending.insert(it, {s.index, Load{}});
      Load& l = it->second;
      l.g += share;
      l.mx += share * cx;
      l.my += share * cy;
    }
  };
  spread(weight_g, footprint.x + footprint.size_x / 2.0, footprint.y + footprint.size_y / 2.0,
         footprint, supports);
  while (!pending.empty()) {
    const auto [k, load] = pending.back();
    pending.pop_back();
    if (!fn(k, load)) return false;
    if (load.g <= 0 || opaque(k)) continue;
    const Box& b = box(k);
    spread(load.g, load.mx / load.g, load.my / load.g, b, supports_of(k));
  }
  return true;
}

}  // namespace palletplan
