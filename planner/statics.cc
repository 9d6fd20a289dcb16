#include "planner/statics.h"

#include <cmath>

namespace palletplan {
namespace {

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool QuadrantsSupported(const Box& box, std::span<const Box> contacts, const Point2& com,
                        double margin_fraction) {
  const double mx = margin_fraction * box.size_x;
  const double my = margin_fraction * box.size_y;
  bool q[4] = {false, false, false, false};  // (-,-) (+,-) (-,+) (+,+)
  for (const Box& c : contacts) {
    const bool lo_x = c.x <= com.x - mx, hi_x = c.max_x() >= com.x + mx;
    const bool lo_y = c.y <= com.y - my, hi_y = c.max_y() >= com.y + my;
    q[0] |= lo_x && lo_y;
    q[1] |= hi_x && lo_y;
    q[2] |= lo_x && hi_y;
    q[3] |= hi_x && hi_y;
  }
  return q[0] && q[1] && q[2] && q[3];
}

bool OppositeEdgesSupported(const Box& box, std::span<const Box> contacts) {
  bool left = false, right = false, front = false, back = false;
  for (const Box& c : contacts) {
    left |= c.x == box.x;
    right |= c.max_x() == box.max_x();
    front |= c.y == box.y;
    back |= c.max_y() == box.max_y();
  }
  return (left && right) || (front && back);
}

}  // namespace

std::vector<Point2> ConvexHull(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const Point2& a, const Point2& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (pts.size() < 3) return pts;
  std::vector<Point2> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

double DepthInside(std::span<const Point2> hull, const Point2& p) {
  if (hull.size() < 3) return -1;
  double depth = INFINITY;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    depth = std::min(depth, Cross(a, b, p) / len);
  }
  return depth;
}

std::vector<Point2> SupportPolygon(std::span<const Box> contacts) {
  std::vector<Point2> corners;
  corners.reserve(4 * contacts.size());
  for (const Box& c : contacts) {
    const double x0 = c.x, x1 = c.max_x(), y0 = c.y, y1 = c.max_y();
    corners.insert(corners.end(), {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}});
  }
  return ConvexHull(std::move(corners));
}

bool CentreOverPolygon(std::span<const Point2> polygon, const Box& box, const Point2& com,
                       double margin_fraction) {
  const double margin = margin_fraction * static_cast<double>(std::min(box.size_x, box.size_y));
  return DepthInside(polygon, com) >= margin - 1e-9;
}

const char* SupportRuleName(SupportRule r) {
  switch (r) {
    case SupportRule::kStatics: return "STATICS";
    case SupportRule::kQuadrants: return "QUADRANTS";
    case SupportRule::kOppositeEdges: return "OPPOSITE_EDGES";
  }
  return "STATICS";
}

bool StandsOn(SupportRule rule, const Box& box, std::span<const Box> contacts, const Point2& com,
              double margin_fraction) {
  if (contacts.empty()) return false;
  switch (rule) {
    case SupportRule::kStatics: {
      int64_t area = 0;
      for (const Box& c : contacts) area += c.base_area();
      if (area >= box.base_area()) return true;  // the whole base rests on something
      return CentreOverPolygon(SupportPolygon(contacts), box, com, margin_fraction);
    }
    case SupportRule::kQuadrants:
      return QuadrantsSupported(box, contacts, com, margin_fraction);
    case SupportRule::kOppositeEdges:
      return OppositeEdgesSupported(box, contacts) &&
             QuadrantsSupported(box, contacts, com, margin_fraction);
  }
  return false;
}

}  // namespace palletplan
