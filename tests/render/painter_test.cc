// The isometric painter against ground truth: at sample points of the
// drawing, the face painted last must belong to the box that a ray from the
// viewer meets first (computed here by slab intersection, independently of
// the painter).
#include "render/painter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace palletplan::render {
namespace {

// Box from corners (x0, y0, z0) - (x1, y1, z1).
Box B(int64_t x0, int64_t y0, int64_t z0, int64_t x1, int64_t y1, int64_t z1) {
  return Box{x0, y0, z0, x1 - x0, y1 - y0, z1 - z0};
}

// The box a viewer at (+inf, +inf, +inf) sees at drawing point q, or -1.
int Truth(const std::vector<Box>& boxes, Point2 q) {
  // A point of the line that projects to q (z = 0); the line is p0 + t (1, 1, 1).
  const double s2 = std::sqrt(2.0), s6 = std::sqrt(6.0);
  const double p0[3] = {(s6 * q.y - s2 * q.x) / 2, (s6 * q.y + s2 * q.x) / 2, 0};
  int best = -1;
  double best_t = -1e300;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const double lo[3] = {double(b.x), double(b.y), double(b.z)};
    const double hi[3] = {double(b.max_x()), double(b.max_y()), double(b.max_z())};
    double t0 = -1e300, t1 = 1e300;
    for (int k = 0; k < 3; ++k) {
      t0 = std::max(t0, lo[k] - p0[k]);
      t1 = std::min(t1, hi[k] - p0[k]);
    }
    if (t0 < t1 && t1 > best_t) {
      best_t = t1;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool Inside(const IsoFace& f, Point2 q) {
  // Convex quadrilateral: q is on the same side of all four edges.
  int sign = 0;
  for (int e = 0; e < 4; ++e) {
    const Point2 a = f.corners[e], b = f.corners[(e + 1) % 4];
    const double cross = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
    if (std::abs(cross) < 1e-9) continue;
    const int s = cross > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

// The box whose face is painted last at q, or -1.
int Painted(const std::vector<IsoFace>& faces, Point2 q) {
  int box = -1;
  for (const IsoFace& f : faces) {
    if (Inside(f, q)) box = f.box;
  }
  return box;
}

// Random points over the drawing of `boxes`; returns how many disagree with
// the ground truth.
int Mismatches(const std::vector<Box>& boxes, const std::vector<IsoFace>& faces, int samples,
               uint32_t seed) {
  double minx = 1e300, maxx = -1e300, miny = 1e300, maxy = -1e300;
  for (const IsoFace& f : faces) {
    for (const Point2& p : f.corners) {
      minx = std::min(minx, p.x), maxx = std::max(maxx, p.x);
      miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    }
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(minx, maxx), uy(miny, maxy);
  int wrong = 0;
  for (int s = 0; s < samples; ++s) {
    const Point2 q{ux(rng), uy(rng)};
    if (Painted(faces, q) != Truth(boxes, q)) ++wrong;
  }
  return wrong;
}

// The three visible faces of each box, box after box in `order`.
std::vector<IsoFace> WholeBoxes(const std::vector<Box>& boxes, const std::vector<int>& order) {
  std::vector<IsoFace> faces;
  for (int i : order) {
    IsoPainting one = PaintIsometric({boxes[i]});
    for (IsoFace f : one.faces) {
      f.box = i;
      faces.push_back(f);
    }
  }
  return faces;
}

TEST(IsoProject, FrontRightCornerIsNearestAndLowest) {
  // The pallet's front-right corner (+x, +y) is drawn lowest; higher z is up.
  EXPECT_GT(IsoProject(1000, 800, 0).y, IsoProject(0, 0, 0).y);
  EXPECT_LT(IsoProject(0, 0, 100).y, IsoProject(0, 0, 0).y);
  // The right side (+x) to the left, the front (+y) to the right.
  EXPECT_LT(IsoProject(1000, 0, 0).x, IsoProject(0, 0, 0).x);
  EXPECT_GT(IsoProject(0, 800, 0).x, IsoProject(0, 0, 0).x);
  // Points along the view direction coincide.
  const Point2 a = IsoProject(10, 20, 30), b = IsoProject(110, 120, 130);
  EXPECT_NEAR(a.x, b.x, 1e-9);
  EXPECT_NEAR(a.y, b.y, 1e-9);
}

TEST(PaintIsometric, CullsTheThreeFacesTurnedAway) {
  const IsoPainting p = PaintIsometric({B(0, 0, 0, 100, 200, 300)});
  ASSERT_EQ(p.faces.size(), 3u);
  EXPECT_EQ(p.faces[0].kind, FaceKind::kTop);
  EXPECT_EQ(p.faces[1].kind, FaceKind::kFront);
  EXPECT_EQ(p.faces[2].kind, FaceKind::kRight);
  for (const IsoFace& f : p.faces) EXPECT_EQ(f.edges, 0xFu);
  EXPECT_TRUE(p.faces[0].label_here);
}

// A long box in front and a box behind its far end: sorting by the minimum
// corner's x + y + z (or by loading order) paints the back box last.
TEST(PaintIsometric, ThreeBoxesWhereDepthSortFails) {
  const std::vector<Box> boxes = {
      B(0, 100, 0, 1000, 200, 100),   // long along x, in front (y >= 100)
      B(900, 0, 0, 1000, 100, 100),   // behind its right end (y <= 100), key 900
      B(0, 100, 100, 100, 200, 200),  // on the long box's left end
  };
  // The scene tells orders apart: minimum-corner sorting is wrong here.
  std::vector<int> by_key = {0, 1, 2};
  std::stable_sort(by_key.begin(), by_key.end(), [&](int a, int b) {
    return boxes[a].x + boxes[a].y + boxes[a].z < boxes[b].x + boxes[b].y + boxes[b].z;
  });
  EXPECT_GT(Mismatches(boxes, WholeBoxes(boxes, by_key), 20000, 1), 100);

  const IsoPainting p = PaintIsometric(boxes);
  EXPECT_EQ(p.pieces, 3);
  EXPECT_EQ(p.unresolved, 0);
  EXPECT_EQ(Mismatches(boxes, p.faces, 20000, 1), 0);
}

// Three disjoint boxes whose overlaps form a cycle (each hides part of the
// next): no order of whole boxes is right; the painter cuts one.
TEST(PaintIsometric, CyclicThreeBoxesAreCut) {
  const std::vector<Box> boxes = {B(0, 1, 4, 6, 5, 9), B(1, 3, 0, 7, 7, 3), B(6, 1, 2, 10, 3, 5)};
  std::vector<int> order = {0, 1, 2};
  do {
    EXPECT_GT(Mismatches(boxes, WholeBoxes(boxes, order), 20000, 2), 0)
        << "order " << order[0] << order[1] << order[2] << " should be wrong";
  } while (std::next_permutation(order.begin(), order.end()));

  const IsoPainting p = PaintIsometric(boxes);
  EXPECT_GT(p.pieces, 3);
  EXPECT_EQ(p.unresolved, 0);
  EXPECT_EQ(Mismatches(boxes, p.faces, 20000, 2), 0);
  // Cut faces are not drawn: every face lies on its box's own boundary, and
  // each box keeps exactly one label spot.
  std::vector<int> labels(boxes.size(), 0);
  for (const IsoFace& f : p.faces) labels[f.box] += f.label_here;
  EXPECT_EQ(labels, std::vector<int>(3, 1));
}

// Random disjoint boxes (stacks and free-standing ones alike).
TEST(PaintIsometric, RandomDisjointScenesMatchRayCasting) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pos(0, 20), len(1, 9);
  int cut_scenes = 0;
  for (int scene = 0; scene < 60; ++scene) {
    std::vector<Box> boxes;
    for (int tries = 0; tries < 400 && boxes.size() < 25; ++tries) {
      const Box b{pos(rng), pos(rng), pos(rng), len(rng), len(rng), len(rng)};
      if (std::none_of(boxes.begin(), boxes.end(),
                       [&](const Box& o) { return Interpenetrate(o, b); })) {
        boxes.push_back(b);
      }
    }
    const IsoPainting p = PaintIsometric(boxes);
    EXPECT_EQ(p.unresolved, 0) << "scene " << scene;
    EXPECT_EQ(Mismatches(boxes, p.faces, 4000, 100 + scene), 0) << "scene " << scene;
    cut_scenes += p.pieces > static_cast<int>(boxes.size());
  }
  // Such loose scenes have cycles now and then; the cutting was exercised.
  EXPECT_GT(cut_scenes, 0);
}

}  // namespace
}  // namespace palletplan::render
