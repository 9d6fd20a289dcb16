// Colours of a picture: per sku, by weight or by loading order, the red of
// boxes that moved in the replay, and the legend that explains them. One
// home for every colour the SVG and the 3D page use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/render.h"
#include "render/scene.h"

namespace palletplan::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  std::string Hex() const;  // "#rrggbb"
  // Each channel times `factor` (face shading; < 1 darker), rounded.
  Rgb Shade(double factor) const;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Boxes that moved past the replay's limits (and the first mover).
inline constexpr Rgb kMovedRed{0xd6, 0x1a, 0x1a};

// The i-th sku colour (i >= 0): ten hand-picked hues, then golden-angle
// hues; none is near kMovedRed.
Rgb SkuColour(int i);

struct LegendEntry {
  std::string label;   // sku, "2.5 kg", "seq 1", "moved past the limits"
  std::string detail;  // e.g. "400 x 300 x 250 mm, 12 of 14 placed"; may be empty
  Rgb colour;
  int count = 0;  // boxes with this colour (0 for ramp stops)
};

struct Colouring {
  std::string title;     // "sku", "weight", "loading order"
  std::vector<Rgb> box;  // per placement (moved boxes already red)
  std::vector<LegendEntry> legend;
  // Per placement: the colour mode's own colour, before the moved red.
  std::vector<Rgb> base;
};

// Colours of `scene`'s placements under `by`. Skus are numbered in the
// order's case type order when it is known, else by first appearance.
Colouring ColourPallet(const PalletScene& scene, ColourBy by);

// Truss parts: one colour per role, paler per layer above the floor.
Rgb TrussRoleColour(truss::PartRole role, int layer);

}  // namespace palletplan::render
