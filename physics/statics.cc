#include "physics/statics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "physics/precheck.h"

namespace palletplan::physics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRow = 16;        // boxes followed along a leaning row
constexpr double kMaxLevel = 100;  // g: above this a row counts as never tipping

// A contact rectangle (mm, the planner's frame) between a box and one of its
// supports.
struct Rect {
  double x0, x1, y0, y1;
};

bool Carries(const Box& under, const Box& box, double gap_mm) {
  const int64_t dz = box.z - under.max_z();
  return dz >= 0 && dz <= gap_mm && FootprintOverlap(under, box) > 0;
}

Rect Overlap(const Box& a, const Box& b) {
  return Rect{
      static_cast<double>(std::max(a.x, b.x)), static_cast<double>(std::min(a.max_x(), b.max_x())),
      static_cast<double>(std::max(a.y, b.y)), static_cast<double>(std::min(a.max_y(), b.max_y()))};
}

// A tower's mass (kg) and centre of mass (mm).
struct Load {
  double mass = 0, x = 0, y = 0, z = 0;
};

// A direction: coordinate u along the push (downhill = larger u).
struct Dir {
  const char* name;
  int axis;  // 0 = x, 1 = y
  int sign;  // +1, -1
  double U(double x, double y) const { return sign * (axis == 0 ? x : y); }
  // Largest u of a rectangle (its downhill edge).
  double Edge(const Rect& r) const {
    return axis == 0 ? (sign > 0 ? r.x1 : -r.x0) : (sign > 0 ? r.y1 : -r.y0);
  }
};
constexpr Dir kDirs[] = {{"+x", 0, 1}, {"-x", 0, -1}, {"+y", 1, 1}, {"-y", 1, -1}};

}  // namespace

std::vector<DirectionStatics> PredictTransportLevels(const Scene& scene,
                                                     const StaticsParams& params) {
  const int n = static_cast<int>(scene.bodies.size());
  // Supports of each body: earlier bodies and statics under its base.
  std::vector<std::vector<std::pair<int, Rect>>> supports(n);  // (body or -1 static, rect)
  for (int i = 0; i < n; ++i) {
    const Box& b = scene.bodies[i].box;
    for (const Box& s : scene.statics) {
      if (Carries(s, b, params.support_gap_mm)) supports[i].push_back({-1, Overlap(s, b)});
    }
    for (int j = 0; j < i; ++j) {
      const Box& u = scene.bodies[j].box;
      if (Carries(u, b, params.support_gap_mm)) supports[i].push_back({j, Overlap(u, b)});
    }
  }
  // Towers: each body with the bodies that rest on it alone, on bodies that
  // do, ..., as one mass with its centre of mass.
  std::vector<Load> load(n);
  {
    std::vector<std::vector<int>> carried(n);
    for (int i = 0; i < n; ++i)
      for (const auto& [j, r] : supports[i])
        if (j >= 0) carried[j].push_back(i);
    std::vector<int> mark(n, -1);
    for (int j = 0; j < n; ++j) {
      const Box& b = scene.bodies[j].box;
      const double m = scene.bodies[j].mass_kg;
      Load t{m, m * (b.x + b.size_x / 2.0), m * (b.y + b.size_y / 2.0), m * (b.z + b.size_z / 2.0)};
      std::vector<int> queue = {j};
      mark[j] = j;
      for (size_t q = 0; q < queue.size(); ++q) {
        for (int u : carried[queue[q]]) {
          if (mark[u] == j) continue;
          bool inside = true;
          for (const auto& [k, r] : supports[u]) inside = inside && k >= 0 && mark[k] == j;
          if (!inside) continue;
          mark[u] = j;
          queue.push_back(u);
          const Box& c = scene.bodies[u].box;
          const double mu = scene.bodies[u].mass_kg;
          t.mass += mu;
          t.x += mu * (c.x + c.size_x / 2.0);
          t.y += mu * (c.y + c.size_y / 2.0);
          t.z += mu * (c.z + c.size_z / 2.0);
        }
      }
      load[j] = {t.mass, t.x / t.mass, t.y / t.mass, t.z / t.mass};
    }
  }

  std::vector<DirectionStatics> out;
  for (const Dir& d : kDirs) {
    DirectionStatics ds;
    ds.direction = d.name;
    ds.slide_g = params.friction;
    // Each body alone: its support edge and its own level.
    std::vector<double> edge(n, -kInf), alone(n, kInf);
    for (int i = 0; i < n; ++i) {
      const Box& b = scene.bodies[i].box;
      for (const auto& [j, r] : supports[i]) edge[i] = std::max(edge[i], d.Edge(r));
      const double h = load[i].z - b.z;
      if (supports[i].empty() || h <= 0) continue;
      alone[i] = std::max(0.0, (edge[i] - d.U(load[i].x, load[i].y)) / h);
    }
    // The box just downhill of each (same base, side within lean_gap_mm,
    // overlapping across and in height), the one with the largest common
    // face.
    std::vector<int> next(n, -1);
    std::vector<int64_t> best(n, 0);
    for (int i = 0; i < n; ++i) {
      const Box& a = scene.bodies[i].box;
      const double a_hi =
          d.sign > 0 ? (d.axis == 0 ? a.max_x() : a.max_y()) : -(d.axis == 0 ? a.x : a.y);
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Box& c = scene.bodies[j].box;
        if (std::abs(c.z - a.z) > params.support_gap_mm) continue;
        const double c_lo =
            d.sign > 0 ? (d.axis == 0 ? c.x : c.y) : -(d.axis == 0 ? c.max_x() : c.max_y());
        if (c_lo < a_hi - 1e-9 || c_lo - a_hi > params.lean_gap_mm) continue;
        const int64_t across = d.axis == 0 ? OverlapLength(a.y, a.max_y(), c.y, c.max_y())
                                           : OverlapLength(a.x, a.max_x(), c.x, c.max_x());
        const int64_t face = across * OverlapLength(a.z, a.max_z(), c.z, c.max_z());
        if (face > best[i]) {
          best[i] = face;
          next[i] = j;
        }
      }
    }
    // Whether the row from `row[0]` downhill holds at level a: each box
    // leans on the next with the force it needs at the top of their common
    // face; the last one must stand with that push.
    auto row_holds = [&](const std::vector<int>& row, double a) {
      double push = 0, push_z = 0;  // from the box before (kg g), its height (mm)
      for (size_t k = 0; k < row.size(); ++k) {
        const int b = row[k];
        const double base = scene.bodies[b].box.z;
        const double moment =
            load[b].mass * (a * (load[b].z - base) - (edge[b] - d.U(load[b].x, load[b].y))) +
            push * (push_z - base);
        if (moment <= 0) return true;  // it stands: nothing further down is pushed
        if (k + 1 == row.size()) return false;
        const int c = row[k + 1];
        const double z = std::min(scene.bodies[b].box.max_z(), scene.bodies[c].box.max_z());
        if (z <= base) return false;
        push = moment / (z - base);
        push_z = z;
      }
      return true;
    };
    ds.tip_g = kInf;
    for (int i = 0; i < n; ++i) {
      double level = alone[i];
      if (next[i] >= 0 && level < kInf) {
        std::vector<int> row = {i};
        for (int k = next[i]; k >= 0 && static_cast<int>(row.size()) < kMaxRow; k = next[k]) {
          if (std::find(row.begin(), row.end(), k) != row.end()) break;
          if (edge[k] == -kInf) break;
          row.push_back(k);
        }
        // The lowest level the row does not hold, by bisection (the moments
        // grow with the level): at least the box's own.
        double lo = level, hi = kMaxLevel;
        if (row_holds(row, hi)) {
          level = kInf;
        } else {
          for (int it = 0; it < 50; ++it) {
            const double mid = (lo + hi) / 2;
            (row_holds(row, mid) ? lo : hi) = mid;
          }
          level = hi;
        }
      }
      if (level < ds.tip_g) {
        ds.tip_g = level;
        ds.tip_box = i;
      }
    }
    ds.level_g = std::min(ds.tip_g, ds.slide_g);
    out.push_back(ds);
  }
  return out;
}

std::vector<DirectionStatics> PredictTransportLevels(const Plan& plan,
                                                     const StaticsParams& params) {
  Scene scene;
  std::vector<int> order;
  internal::PlanScene(plan, &scene, &order);
  std::vector<DirectionStatics> out = PredictTransportLevels(scene, params);
  for (DirectionStatics& d : out) {
    if (d.tip_box >= 0) d.tip_box = order[d.tip_box];
  }
  return out;
}

}  // namespace palletplan::physics
