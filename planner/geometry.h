// Axis-aligned boxes in integer millimetres, the geometry every module shares.
//
// Frame (see docs/FORMATS.md): origin at a corner of the pallet deck's top face,
// x along the pallet length, y along its width, z up.
#pragma once

#include <algorithm>
#include <cstdint>

namespace palletplan {

// A box as placed: minimum corner (x, y, z) and extents (size_x, size_y,
// size_z), all in millimetres. Extents are > 0 in every valid box.
struct Box {
  int64_t x = 0, y = 0, z = 0;
  int64_t size_x = 0, size_y = 0, size_z = 0;

  int64_t max_x() const { return x + size_x; }
  int64_t max_y() const { return y + size_y; }
  int64_t max_z() const { return z + size_z; }
  int64_t volume() const { return size_x * size_y * size_z; }
  int64_t base_area() const { return size_x * size_y; }
  friend bool operator==(const Box&, const Box&) = default;
};

// Length of the overlap of [a0, a1) and [b0, b1); 0 when they do not overlap.
inline int64_t OverlapLength(int64_t a0, int64_t a1, int64_t b0, int64_t b1) {
  return std::max<int64_t>(0, std::min(a1, b1) - std::max(a0, b0));
}

// Area of the overlap of the two boxes' footprints (top view), in mm².
inline int64_t FootprintOverlap(const Box& a, const Box& b) {
  return OverlapLength(a.x, a.max_x(), b.x, b.max_x()) *
         OverlapLength(a.y, a.max_y(), b.y, b.max_y());
}

// The overlap of the two footprints (top view) as a box at a's height; its
// x/y extents are 0 when the footprints do not overlap.
inline Box FootprintIntersection(const Box& a, const Box& b) {
  Box c = a;
  c.x = std::max(a.x, b.x);
  c.y = std::max(a.y, b.y);
  c.size_x = std::max<int64_t>(0, std::min(a.max_x(), b.max_x()) - c.x);
  c.size_y = std::max<int64_t>(0, std::min(a.max_y(), b.max_y()) - c.y);
  return c;
}

// True when the interiors of the two boxes intersect (touching faces do not).
inline bool Interpenetrate(const Box& a, const Box& b) {
  return OverlapLength(a.x, a.max_x(), b.x, b.max_x()) > 0 &&
         OverlapLength(a.y, a.max_y(), b.y, b.max_y()) > 0 &&
         OverlapLength(a.z, a.max_z(), b.z, b.max_z()) > 0;
}

// The smallest box containing both.
inline Box BoundingBox(const Box& a, const Box& b) {
  const int64_t x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y), z0 = std::min(a.z, b.z);
  return Box{x0, y0, z0, std::max(a.max_x(), b.max_x()) - x0, std::max(a.max_y(), b.max_y()) - y0,
             std::max(a.max_z(), b.max_z()) - z0};
}

}  // namespace palletplan
