#include "render/painter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <utility>

namespace palletplan::render {
namespace {

struct Piece {
  Box b;
  int box = 0;  // index of the input box it is part of
};

// Ranges of the three functions that are constant along the view direction:
// y - x, z - x, z - y. Two projections overlap (with positive area) exactly
// when all three open ranges overlap.
struct Shadow {
  int64_t u0, u1, v0, v1, w0, w1;
};

Shadow ShadowOf(const Box& b) {
  return {b.y - b.max_x(), b.max_y() - b.x, b.z - b.max_x(),
          b.max_z() - b.x, b.z - b.max_y(), b.max_z() - b.y};
}

int64_t Min(const Box& b, int axis) { return axis == 0 ? b.x : axis == 1 ? b.y : b.z; }
int64_t Max(const Box& b, int axis) {
  return axis == 0 ? b.max_x() : axis == 1 ? b.max_y() : b.max_z();
}

// +1: a lies behind b (b may hide a); -1: b behind a; 0: no separating axis
// (intersecting interiors).
int Behind(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k) {
    if (Max(a, k) <= Min(b, k)) return 1;
    if (Max(b, k) <= Min(a, k)) return -1;
  }
  return 0;
}

struct Graph {
  std::vector<std::vector<int>> succ, pred;
};

Graph BuildGraph(const std::vector<Piece>& pieces) {
  const int n = static_cast<int>(pieces.size());
  std::vector<Shadow> s(n);
  for (int i = 0; i < n; ++i) s[i] = ShadowOf(pieces[i].b);
  std::vector<int> by_u(n);
  std::iota(by_u.begin(), by_u.end(), 0);
  std::sort(by_u.begin(), by_u.end(), [&](int a, int b) { return s[a].u0 < s[b].u0; });
  Graph g{std::vector<std::vector<int>>(n), std::vector<std::vector<int>>(n)};
  for (int ii = 0; ii < n; ++ii) {
    const int i = by_u[ii];
    for (int jj = ii + 1; jj < n && s[by_u[jj]].u0 < s[i].u1; ++jj) {
      const int j = by_u[jj];
      if (!(s[i].v0 < s[j].v1 && s[j].v0 < s[i].v1 && s[i].w0 < s[j].w1 && s[j].w0 < s[i].w1)) {
        continue;
      }
      const int behind = Behind(pieces[i].b, pieces[j].b);
      if (behind == 0) continue;
      const int from = behind > 0 ? i : j, to = behind > 0 ? j : i;
      g.succ[from].push_back(to);
      g.pred[to].push_back(from);
    }
  }
  return g;
}

int64_t DepthKey(const Box& b) { return b.x + b.y + b.z; }

// A cycle among the pieces not yet ordered (`indegree` > 0), as a list of
// pieces each of which lies behind the previous one.
std::vector<int> FindCycle(const Graph& g, const std::vector<int>& indegree, int start) {
  std::vector<int> seen_at(indegree.size(), -1), walk;
  int cur = start;
  while (seen_at[cur] < 0) {
    seen_at[cur] = static_cast<int>(walk.size());
    walk.push_back(cur);
    for (int p : g.pred[cur]) {
      if (indegree[p] > 0) {
        cur = p;
        break;
      }
    }
  }
  return std::vector<int>(walk.begin() + seen_at[cur], walk.end());
}

// Cuts one of a, b by a face plane of the other that passes through its
// interior; false when there is none.
bool CutPair(std::vector<Piece>& pieces, int a, int b) {
  for (const auto& [cut, by] : {std::pair{a, b}, std::pair{b, a}}) {
    const Box c = pieces[cut].b, o = pieces[by].b;
    for (int k = 0; k < 3; ++k) {
      for (const int64_t plane : {Min(o, k), Max(o, k)}) {
        if (Min(c, k) < plane && plane < Max(c, k)) {
          Box low = c, high = c;
          int64_t* low_size = k == 0 ? &low.size_x : k == 1 ? &low.size_y : &low.size_z;
          int64_t* high_min = k == 0 ? &high.x : k == 1 ? &high.y : &high.z;
          int64_t* high_size = k == 0 ? &high.size_x : k == 1 ? &high.size_y : &high.size_z;
          *low_size = plane - Min(c, k);
          *high_min = plane;
          *high_size = Max(c, k) - plane;
          pieces[cut].b = low;
          pieces.push_back({high, pieces[cut].box});
          return true;
        }
      }
    }
  }
  return false;
}

// Painting order of `pieces`, cutting pieces on cycles (appends to pieces).
std::vector<int> Order(std::vector<Piece>& pieces, int* unresolved) {
  int cuts_left = 4 * static_cast<int>(pieces.size()) + 64;
  while (true) {
    const int n = static_cast<int>(pieces.size());
    const Graph g = BuildGraph(pieces);
    std::vector<int> indegree(n);
    for (int i = 0; i < n; ++i) indegree[i] = static_cast<int>(g.pred[i].size());
    using Entry = std::pair<int64_t, int>;  // (depth key, piece)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> ready;
    for (int i = 0; i < n; ++i) {
      if (indegree[i] == 0) ready.push({DepthKey(pieces[i].b), i});
    }
    std::vector<int> order;
    order.reserve(n);
    bool cut = false;
    while (static_cast<int>(order.size()) < n) {
      if (ready.empty()) {
        // A cycle: cut it, or (no plane, or out of budget) break it at the
        // piece with the smallest key.
        int start = -1;
        for (int i = 0; i < n; ++i) {
          if (indegree[i] > 0 && (start < 0 || DepthKey(pieces[i].b) < DepthKey(pieces[start].b)))
            start = i;
        }
        const std::vector<int> cycle = FindCycle(g, indegree, start);
        if (cuts_left > 0) {
          for (size_t c = 0; c < cycle.size() && !cut; ++c) {
            cut = CutPair(pieces, cycle[c], cycle[(c + 1) % cycle.size()]);
          }
        }
        if (cut) {
          --cuts_left;
          break;
        }
        ++*unresolved;
        indegree[start] = 0;
        ready.push({DepthKey(pieces[start].b), start});
      }
      const int i = ready.top().second;
      ready.pop();
      if (indegree[i] < 0) continue;  // already placed (a broken cycle's entry)
      indegree[i] = -1;
      order.push_back(i);
      for (int j : g.succ[i]) {
        if (indegree[j] > 0 && --indegree[j] == 0) ready.push({DepthKey(pieces[j].b), j});
      }
    }
    if (!cut) return order;
  }
}

}  // namespace

Point2 IsoProject(double x, double y, double z) {
  static const double kInvSqrt2 = 1 / std::sqrt(2.0), kInvSqrt6 = 1 / std::sqrt(6.0);
  return {(y - x) * kInvSqrt2, (x + y - 2 * z) * kInvSqrt6};
}

IsoPainting PaintIsometric(const std::vector<Box>& boxes) {
  std::vector<Piece> pieces;
  pieces.reserve(boxes.size());
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i) pieces.push_back({boxes[i], i});
  IsoPainting out;
  const std::vector<int> order = Order(pieces, &out.unresolved);
  out.pieces = static_cast<int>(pieces.size());
  std::vector<bool> labelled(boxes.size(), false);
  out.faces.reserve(3 * order.size());
  for (int i : order) {
    const Box& p = pieces[i].b;
    const Box& o = boxes[pieces[i].box];
    const double x0 = p.x, y0 = p.y, z0 = p.z, x1 = p.max_x(), y1 = p.max_y(), z1 = p.max_z();
    auto edges = [](bool e0, bool e1, bool e2, bool e3) {
      return unsigned{e0} | unsigned{e1} << 1 | unsigned{e2} << 2 | unsigned{e3} << 3;
    };
    if (p.max_z() == o.max_z()) {
      IsoFace f{pieces[i].box,
                FaceKind::kTop,
                {IsoProject(x0, y0, z1), IsoProject(x1, y0, z1), IsoProject(x1, y1, z1),
                 IsoProject(x0, y1, z1)},
                edges(p.y == o.y, p.max_x() == o.max_x(), p.max_y() == o.max_y(), p.x == o.x)};
      const double cx = o.x + o.size_x / 2.0, cy = o.y + o.size_y / 2.0;
      if (!labelled[pieces[i].box] && x0 <= cx && cx <= x1 && y0 <= cy && cy <= y1) {
        f.label_here = true;
        labelled[pieces[i].box] = true;
      }
      out.faces.push_back(f);
    }
    if (p.max_y() == o.max_y()) {
      out.faces.push_back(
          {pieces[i].box,
           FaceKind::kFront,
           {IsoProject(x0, y1, z0), IsoProject(x1, y1, z0), IsoProject(x1, y1, z1),
            IsoProject(x0, y1, z1)},
           edges(p.z == o.z, p.max_x() == o.max_x(), p.max_z() == o.max_z(), p.x == o.x)});
    }
    if (p.max_x() == o.max_x()) {
      out.faces.push_back(
          {pieces[i].box,
           FaceKind::kRight,
           {IsoProject(x1, y0, z0), IsoProject(x1, y1, z0), IsoProject(x1, y1, z1),
            IsoProject(x1, y0, z1)},
           edges(p.z == o.z, p.max_y() == o.max_y(), p.max_z() == o.max_z(), p.y == o.y)});
    }
  }
  return out;
}

}  // namespace palletplan::render
