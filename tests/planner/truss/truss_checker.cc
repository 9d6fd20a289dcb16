#include "tests/planner/truss/truss_checker.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace palletplan::truss::testing {
namespace {

struct Interval {
  int64_t lo, hi;
};

// Support rectangles under `part` (footprint intersections), floor included.
std::vector<Box> Contacts(const Box& part, const std::vector<Box>& supports, int64_t L,
                          int64_t W) {
  std::vector<Box> out;
  std::vector<Box> under = supports;
  if (part.z == 0) under.push_back(Box{0, 0, -1, L, W, 1});
  for (const Box& s : under) {
    const int64_t x0 = std::max(part.x, s.x), x1 = std::min(part.x + part.size_x, s.x + s.size_x);
    const int64_t y0 = std::max(part.y, s.y), y1 = std::min(part.y + part.size_y, s.y + s.size_y);
    if (x1 > x0 && y1 > y0) out.push_back(Box{x0, y0, 0, x1 - x0, y1 - y0, 1});
  }
  return out;
}

// 1 mm strips along one axis: the moment of the supported area about the
// centroid on each side, over the maximum breadth * len^2 / 8.
double Strips(int64_t lo, int64_t len, int64_t breadth, const std::vector<Interval>& along,
              const std::vector<int64_t>& widths) {
  const double c = lo + len / 2.0;
  double low = 0, high = 0;
  for (int64_t t = lo; t < lo + len; ++t) {
    double covered = 0;
    for (size_t i = 0; i < along.size(); ++i) {
      if (along[i].lo <= t && t < along[i].hi) covered += static_cast<double>(widths[i]);
    }
    const double mid = t + 0.5;
    if (mid < c) low += covered * (c - mid);
    if (mid > c) high += covered * (mid - c);
  }
  const double max = static_cast<double>(breadth) * len * len / 8.0;
  return std::min(low, high) / max;
}

}  // namespace

double StripStabilityX(const Box& part, const std::vector<Box>& supports, int64_t L, int64_t W) {
  std::vector<Interval> along;
  std::vector<int64_t> widths;
  for (const Box& c : Contacts(part, supports, L, W)) {
    along.push_back({c.x, c.x + c.size_x});
    widths.push_back(c.size_y);
  }
  return Strips(part.x, part.size_x, part.size_y, along, widths);
}

double StripStabilityY(const Box& part, const std::vector<Box>& supports, int64_t L, int64_t W) {
  std::vector<Interval> along;
  std::vector<int64_t> widths;
  for (const Box& c : Contacts(part, supports, L, W)) {
    along.push_back({c.y, c.y + c.size_y});
    widths.push_back(c.size_x);
  }
  return Strips(part.y, part.size_y, part.size_x, along, widths);
}

std::vector<std::string> CheckTrussPlan(const TrussJob& job, const TrussPlan& plan) {
  std::vector<std::string> errors;
  auto err = [&](const std::string& s) { errors.push_back(s); };
  const int64_t L = job.bin_length_mm, W = job.bin_width_mm;
  const TrussParams& p = job.params;
  const int64_t gap = static_cast<int64_t>(std::ceil(p.gap_mm - 1e-9));

  if (plan.parts.size() != job.parts.size()) {
    err("plan has " + std::to_string(plan.parts.size()) + " part entries, job has " +
        std::to_string(job.parts.size()));
    return errors;
  }
  std::map<int, std::vector<int>> by_bin;  // bin -> job part indices
  std::set<int> seqs;
  std::map<std::string, int> bin_of_truss;
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PartPlacement& e = plan.parts[i];
    const TrussPart& part = job.parts[i];
    const std::string name = part.part_id;
    if (e.part_id != part.part_id) err(name + ": entry " + std::to_string(i) + " is " + e.part_id);
    const bool too_long = part.length_mm > L && L < p.min_inside_fraction * part.length_mm - 1e-9;
    if (too_long && e.status != PartStatus::kNotPlaced) {
      err(name + ": longer than L / min_inside_fraction but not NOT_PLACED");
    }
    if (e.status != PartStatus::kInBin) {
      if (e.reason.empty()) err(name + ": not in a bin and no reason");
      if (e.bin != -1) err(name + ": not in a bin but bin = " + std::to_string(e.bin));
      continue;
    }
    if (e.bin < 0 || e.bin >= static_cast<int>(plan.bins.size())) {
      err(name + ": bin index " + std::to_string(e.bin) + " out of range");
      continue;
    }
    if (plan.bins[e.bin].truss_id != part.truss_id) {
      err(name + ": in bin " + std::to_string(e.bin) + " of truss " +
          plan.bins[e.bin].truss_id + ", its truss is " + part.truss_id);
    }
    if (auto [it, ok] = bin_of_truss.emplace(part.truss_id, e.bin); !ok && it->second != e.bin) {
      // Two bins for one truss are fine only when the first was complete and
      // the slot reused; a truss never spans two bins.
      err(name + ": truss " + part.truss_id + " spans bins " + std::to_string(it->second) +
          " and " + std::to_string(e.bin));
    }
    if (e.seq < 1 || !seqs.insert(e.seq).second) err(name + ": seq " + std::to_string(e.seq));
    const Box& b = e.box;
    if (b.size_x != part.length_mm || b.size_y != part.width_mm || b.size_z != part.thickness_mm) {
      err(name + ": box extents differ from the part's length x width x thickness");
    }
    const bool left = part.side == PartSide::kLeft;
    // Half: left [W/2, W], right [0, W/2] (compare doubled to stay integer).
    if (b.y < 0 || b.y + b.size_y > W || (left ? 2 * b.y < W : 2 * (b.y + b.size_y) > W)) {
      err(name + ": not inside the " + std::string(left ? "left" : "right") + " half (y " +
          std::to_string(b.y) + ".." + std::to_string(b.y + b.size_y) + ")");
    }
    const int64_t inside = std::max<int64_t>(0, std::min(b.x + b.size_x, L) - std::max<int64_t>(b.x, 0));
    if (inside < p.min_inside_fraction * b.size_x - 1e-9) {
      err(name + ": only " + std::to_string(inside) + " of " + std::to_string(b.size_x) +
          " mm inside the bin");
    }
    if (b.z < 0) err(name + ": below the floor");
    by_bin[e.bin].push_back(static_cast<int>(i));
  }
  if (static_cast<int>(seqs.size()) > 0 && *seqs.rbegin() != static_cast<int>(seqs.size())) {
    err("seq is not 1..n");
  }

  for (auto& [bin, members] : by_bin) {
    std::map<int, int> layer;  // part index -> layer
    // In placement order so supports have their layer first.
    std::sort(members.begin(), members.end(),
              [&](int a, int b) { return plan.parts[a].seq < plan.parts[b].seq; });
    for (size_t m = 0; m < members.size(); ++m) {
      const int i = members[m];
      const Box& b = plan.parts[i].box;
      const std::string name = job.parts[i].part_id;
      std::vector<Box> supports;
      int lay = 1;
      for (size_t n = 0; n < members.size(); ++n) {
        if (n == m) continue;
        const int j = members[n];
        const Box& o = plan.parts[j].box;
        const int64_t ox = std::min(b.x + b.size_x, o.x + o.size_x) - std::max(b.x, o.x);
        const int64_t oy = std::min(b.y + b.size_y, o.y + o.size_y) - std::max(b.y, o.y);
        const int64_t oz = std::min(b.z + b.size_z, o.z + o.size_z) - std::max(b.z, o.z);
        if (ox > 0 && oy > 0 && oz > 0 && i < j) {
          err(name + " and " + job.parts[j].part_id + " overlap");
        }
        if (oz > 0 && n > m) {
          // Same layer: horizontal clearance >= gap in x or in y.
          const int64_t sx = std::max(o.x - (b.x + b.size_x), b.x - (o.x + o.size_x));
          const int64_t sy = std::max(o.y - (b.y + b.size_y), b.y - (o.y + o.size_y));
          if (std::max(sx, sy) < gap) {
            err(name + " and " + job.parts[j].part_id + ": clearance " +
                std::to_string(std::max(sx, sy)) + " mm < gap " + std::to_string(gap));
          }
        }
        if (o.z + o.size_z == b.z && ox > 0 && oy > 0) {
          if (n > m) {
            err(name + " rests on " + job.parts[j].part_id + ", placed after it");
          } else {
            supports.push_back(o);
            lay = std::max(lay, layer[j] + 1);
          }
        }
      }
      if (b.z > 0 && supports.empty()) err(name + ": floats at z " + std::to_string(b.z));
      layer[i] = lay;
      if (lay > p.max_layers) {
        err(name + ": layer " + std::to_string(lay) + " > " + std::to_string(p.max_layers));
      }
      const double sx = StripStabilityX(b, supports, L, W);
      if (sx < p.stability_threshold - 1e-6) {
        err(name + ": stability factor along the length " + std::to_string(sx) + " < " +
            std::to_string(p.stability_threshold));
      }
      if (p.lateral_stability) {
        const double sy = StripStabilityY(b, supports, L, W);
        if (sy < p.stability_threshold - 1e-6) {
          err(name + ": stability factor across " + std::to_string(sy) + " < " +
              std::to_string(p.stability_threshold));
        }
      }
    }
  }
  return errors;
}

}  // namespace palletplan::truss::testing
