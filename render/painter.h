// Hidden-surface removal for the isometric view: the painter's algorithm on
// axis-aligned boxes, in an order that is correct for any set of boxes whose
// interiors do not intersect.
//
// View: from the front-right corner above, along d = (-1, -1, -1) (the
// viewer sits toward +x, +y, +z). A viewer there sees the top (+z), front
// (+y) and right (+x) faces of every box; the other three are culled.
//
// Order: box A must be painted before box B when their projections overlap
// and B lies in front, i.e. A.max_k <= B.min_k on some axis k (for two
// disjoint boxes whose projections overlap, every separating axis says the
// same). This relation can have cycles even for disjoint axis-aligned boxes
// (three long boxes, each over the next), where no order of whole boxes is
// right. A box on such a cycle is cut, by the plane of a face of its
// neighbour on the cycle, into two boxes; once no face plane of a box on a
// cycle cuts a neighbour, the cycle is gone (the sum of the minimum corner
// grows along every arc), so the cutting ends. Cut faces are never drawn
// (the other piece covers them) and cut edges are not stroked.
//
// Cost: O(n log n + pairs whose projections overlap) per pass; one pass
// when there is no cycle.
#pragma once

#include <array>
#include <vector>

#include "planner/geometry.h"

namespace palletplan::render {

// A point of the drawing plane, mm; y grows downward (as in SVG).
struct Point2 {
  double x = 0, y = 0;
};

// Orthographic isometric projection of plan point (x, y, z):
// (x', y') = ((y - x) / sqrt 2, (x + y - 2 z) / sqrt 6). The pallet's right
// side (+x) is drawn to the lower left, its front (+y) to the lower right.
Point2 IsoProject(double x, double y, double z);

enum class FaceKind { kTop, kFront, kRight };  // the +z, +y and +x face

struct IsoFace {
  int box = 0;  // index into the boxes given to PaintIsometric
  FaceKind kind = FaceKind::kTop;
  std::array<Point2, 4> corners;  // projected, a convex quadrilateral
  // Bit i set: the edge corners[i] -> corners[(i + 1) % 4] is an edge of
  // the box (not a cut made by the splitting).
  unsigned edges = 0xF;
  // This face holds the centre of the box's top face (where its label goes).
  bool label_here = false;
};

struct IsoPainting {
  std::vector<IsoFace> faces;  // in painting order, back to front
  int pieces = 0;              // boxes after cutting (the input count when no cycle)
  // Boxes drawn out of order because cutting found no plane within its
  // budget. 0 whenever the input boxes are disjoint.
  int unresolved = 0;
};

// The visible faces of `boxes` in painting order. Boxes with intersecting
// interiors (not a valid plan) are drawn in the order of their minimum
// corner's x + y + z, like any tie.
IsoPainting PaintIsometric(const std::vector<Box>& boxes);

}  // namespace palletplan::render
