// Rigid-body statics of a built load under a horizontal acceleration: where
// the transport test should find each direction's limit. The replay uses it
// to choose the levels it simulates (physics/replay.h, transport test); the
// simulation decides.
//
// Model (a prediction, not a proof): the load as planned, every box rigid,
// friction `friction` at every contact. A horizontal acceleration a = level
// * g pushes the load along the direction ("+x": toward +x).
//  - Sliding: every interface needs a friction ratio of a / g, so some box
//    slides at level = friction.
//  - Tipping: a box tips with its tower (itself, the boxes that stand on
//    it alone, the boxes that stand on those alone, ...) about the downhill
//    edge of its support when the tower's centre of mass, moved downhill by
//    level times its height above the support, passes that edge: level =
//    (edge - centre) / height. Boxes that stand on it and on others are left
//    out: they share their load out as the box gives way.
//  - Leaning: a box that would tip leans on the box just downhill of it
//    (standing on the same level, its side within lean_gap_mm) with the
//    force it needs, at the top of their common face; that box tips when its
//    own moment and the push pass its support edge, or leans on the next.
//    A row's level is the lowest at which its last box gives way.
// Not modelled: other side contacts (a push along a row adds to the last
// box's friction, which is taken as friction alone), boxes straddling rows,
// the solver's compliance (Bullet lets a tall stack sway by millimetres
// before a rigid one would tip, and the transport test counts 10 mm).
#pragma once

#include <string>
#include <vector>

#include "physics/replay.h"
#include "planner/plan.h"

namespace palletplan::physics {

struct DirectionStatics {
  std::string direction;  // "+x", "-x", "+y", "-y"
  double tip_g = 0;       // lowest level at which a box tips (+inf: none)
  int tip_box = -1;       // that box (index in the scene's bodies / plan placements)
  double slide_g = 0;     // lowest level at which a box slides (= friction)
  double level_g = 0;     // min(tip_g, slide_g): what the load should hold
};

struct StaticsParams {
  double friction = 0.5;
  // Boxes are supported by a box (or static) whose top is at most this far
  // below their base (as ReplayParams::support_gap_mm).
  double support_gap_mm = 2.0;
  // A box leans on a neighbour whose side is at most this far away.
  double lean_gap_mm = 3.0;
};

// The four directions of a scene, in the transport test's order (+x, -x, +y,
// -y). Bodies are taken in loading order: a body's supports come before it
// (a scene that passed the replay's pre-checks).
std::vector<DirectionStatics> PredictTransportLevels(const Scene& scene,
                                                     const StaticsParams& params = {});

// The same for a plan on its deck (placements in seq order; tip_box is the
// placement's index).
std::vector<DirectionStatics> PredictTransportLevels(const Plan& plan,
                                                     const StaticsParams& params = {});

}  // namespace palletplan::physics
