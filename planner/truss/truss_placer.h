// The truss bin placer: Azam, "Three-Dimensional Bin Packing Method for
// Intelligent Sorting of Over-Sized Parts in a Robot Cell" (M.Sc. thesis,
// U. Manitoba 2018), chapter 3, with the metrics of §4.2.
//
// Roof-truss members leave the saw one at a time, in an order nobody chose for
// stacking. Each goes online (no look-ahead beyond the buffer) into the open
// sorting bin of its truss: left parts in the left half, right parts in the
// right half, chords at the outer edge of their half centred along the bin,
// webs beside the chords near the top corner, by extreme-point first fit,
// with at least `min_inside_fraction` of the length inside the bin (the rest
// overhangs an open end), a gap to neighbours, at most `max_layers` parts
// high, and the stability factor S = A·X of §3.5.1 above the threshold in
// both quadrants. A part with no valid spot waits in the buffer bin, which is
// retried after every placement.
//
// Geometry (docs/TRUSS.md has the picture): bin frame with the origin at the
// inner floor corner, x along the bin length (the parts' long axis), y across
// the bin, z up. The open ends are x = 0 ("bottom") and x = length ("top").
// The left half is y in [width/2, width] (the outer edge y = width), the right
// half y in [0, width/2] (outer edge y = 0): seen from the bottom end looking
// towards +x with z up, +y is to the left. Parts lie flat: length along x,
// width along y, thickness along z.
//
// This library links neither gRPC nor Bullet; the physics replay of the bins
// is physics/truss_replay.h, which fills TrussBin::verification.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/geometry.h"
#include "planner/verdict.h"

namespace palletplan::truss {

enum class PartSide { kLeft = 0, kRight = 1 };
enum class PartRole { kTopChord = 0, kBottomChord = 1, kWebMiddle = 2, kWebSide = 3 };

const char* PartSideName(PartSide s);  // "LEFT", "RIGHT"
const char* PartRoleName(PartRole r);  // "TOP_CHORD", "BOTTOM_CHORD", "WEB_MIDDLE", "WEB_SIDE"
std::optional<PartSide> ParsePartSide(const std::string& name);  // exact docs/FORMATS.md names
std::optional<PartRole> ParsePartRole(const std::string& name);
inline bool IsChord(PartRole r) { return r == PartRole::kTopChord || r == PartRole::kBottomChord; }

// ---- Rules and strategy: every default is the thesis' (or documented) ----

// Order in which a web tries the extreme points (docs/TRUSS.md).
enum class WebOrder {
  // §3.3 literally: stacked on placed webs first, then on the floor beside
  // the chords at the top corner, then on the floor elsewhere along x.
  kStackFirst = 0,
  // Lowest spot first (floor before stacking), then outermost column, then
  // nearest the top corner.
  kFloorFirst = 1,
};

struct TrussParams {
  // §3.3: gap kept to every neighbouring part in the same layer, in x and y
  // (the robot's clearance), mm.
  double gap_mm = 15;
  // §3.3: share of a part's length that must lie inside [0, length] of the bin.
  double min_inside_fraction = 2.0 / 3.0;
  // §3.3: at most this many parts stacked on one another (a floor part is
  // layer 1).
  int max_layers = 3;
  // §3.5.1, §5: minimum percentage stability factor S% = S^Q / (L^2/8) in
  // each of the two quadrants either side of the centroid (0.10 = 10 %).
  double stability_threshold = 0.10;
  // Also require S% >= threshold across the width (quadrants either side of
  // the centroid in y, normalised by W^2/8). The thesis treats one dimension;
  // this is the same rule turned 90° so a part cannot tip sideways.
  bool lateral_stability = true;
  // Chords are centred along the bin (x centre at length/2, §3.3 "X/Y center
  // of that part is placed to the Y center of the bin"); false: chords take
  // extreme points like webs.
  bool chords_centred = true;
  // Width kept free for chords at the outer edge of each half until the first
  // chord of that half arrives (webs start beyond it, plus the gap), mm; then
  // the lane is the widest chord placed there. Default: the widest chord
  // stock, 2x6 lumber (140 mm), so a late wide chord still finds its edge.
  double chord_lane_mm = 140;
  WebOrder web_order = WebOrder::kStackFirst;
  // False (default): chords stack only on chords, webs only on webs, so the
  // assembler can take the chords first (§3.3, §6.2.2).
  bool mix_chords_and_webs = false;
  // Buffer bin capacity in parts; 0 = unlimited (the thesis gives none).
  int buffer_capacity = 0;
};

// Clips nothing; returns INVALID_ARGUMENT naming the field when a rule is out
// of range: gap_mm >= 0, 0 < min_inside_fraction <= 1, max_layers >= 1,
// 0 <= stability_threshold <= 1, chord_lane_mm >= 0, buffer_capacity >= 0,
// all finite.
absl::Status ValidateParams(const TrussParams& params);

// ---- Raw input, as received (proto / JSON converted 1:1) ----

struct RawTrussPart {
  std::string part_id;
  std::string truss_id;
  std::string label;  // optional; when given it must agree with side and role
  // Unknown names become std::nullopt at the edge so the builder names the field.
  std::optional<PartSide> side;
  std::optional<PartRole> role;
  double length_mm = 0;     // along the bin (x)
  double width_mm = 0;      // across the bin (y), lying flat
  double thickness_mm = 0;  // vertical (z), lying flat
  double weight_kg = 0;
};

// docs/FORMATS.md `bins`: the sorting bins and the rules. A rule field that is
// absent (std::nullopt) takes the TrussParams default given to the builder.
struct RawTrussBins {
  int64_t count = 0;
  double length_mm = 0;
  double width_mm = 0;
  std::optional<double> max_layers;
  std::optional<double> gap_mm;
  std::optional<double> min_inside_fraction;
  std::optional<double> stability_threshold;
};

struct RawTrussJob {
  std::string job_id;
  RawTrussBins bins;
  // Optional list of the trusses of the job; when non-empty, a part naming
  // another truss is an error ("unknown truss"). Empty: the trusses are those
  // the parts name.
  std::vector<std::string> truss_ids;
  std::vector<RawTrussPart> parts;  // in saw order
};

// ---- Validated job ----

struct TrussPart {
  std::string part_id, truss_id, label;
  PartSide side = PartSide::kLeft;
  PartRole role = PartRole::kWebMiddle;
  int64_t length_mm = 0, width_mm = 0, thickness_mm = 0;  // rounded up
  int64_t weight_g = 0;
};

struct TrussJob {
  std::string job_id;
  int bin_count = 0;
  int64_t bin_length_mm = 0;  // inner x extent, rounded down
  int64_t bin_width_mm = 0;   // inner y extent, rounded down
  std::vector<std::string> truss_ids;  // in order of first appearance
  std::vector<TrussPart> parts;        // saw order
  TrussParams params;  // the builder's defaults overridden by the job's bins fields
};

struct TrussLimits {
  int64_t max_parts = 5000;
  int64_t max_bins = 100;
  double max_dimension_mm = 100000;  // 100 m
  double max_weight_kg = 10000;
};

// Validates and converts. Errors: INVALID_ARGUMENT with the field path, the
// part and the rule, e.g. "parts[7] (T2-LCT1).length_mm: must be > 0, got 0";
// duplicate part ids ("parts[9] (T1-LWM2).part_id: duplicate of parts[3]"),
// unknown truss, empty ids, unknown side / role, a label that contradicts
// side or role, non-finite or absurd numbers; RESOURCE_EXHAUSTED over
// `limits`. Parts that are valid but can never be placed (too long, too
// wide) are not errors: PlanTruss reports them.
absl::StatusOr<TrussJob> BuildTrussJob(const RawTrussJob& raw, const TrussParams& defaults = {},
                                       const TrussLimits& limits = {});

// ---- Output ----

enum class PartStatus {
  kInBin = 0,      // placed in `bin` at `box`
  kInBuffer = 1,   // still in the buffer bin when the saw file ended
  kNotPlaced = 2,  // can never satisfy the rules (or the buffer was full)
};
const char* PartStatusName(PartStatus s);  // "IN_BIN", "IN_BUFFER", "NOT_PLACED"

struct PartPlacement {
  std::string part_id;
  int part_index = 0;  // index in TrussJob::parts
  PartStatus status = PartStatus::kNotPlaced;
  int bin = -1;        // index in TrussPlan::bins when kInBin, else -1
  int seq = 0;         // placement order over all bins, from 1; 0 when not in a bin
  Box box;             // bin frame, mm; meaningful when kInBin
  int layer = 0;       // 1 = on the floor
  double stability_x = 0;  // min over the two quadrants of S% along the length
  double stability_y = 0;  // same across the width (1 when lateral check off)
  std::string reason;  // why in buffer / not placed; empty when in a bin
};

// §4.2 metrics of one side (eqs. 6-13), fractions in [0, 1] (overall ones may
// exceed 1). Z_max = top of the highest part of the side; 0 parts: all 0.
struct SideMetrics {
  int parts = 0;
  int64_t z_max_mm = 0;
  double in_bin_volume_utilisation = 0;  // eq. 6/7: volume inside the bin / ((L/2) W Zmax)
  double overall_volume_utilisation = 0; // eq. 8/9: whole volume / ((L/2) W Zmax)
  double in_bin_packing_density = 0;     // eq. 10/11: inside volume / inside bounding box
  double overall_packing_density = 0;    // eq. 12/13: whole volume / bounding box
};

// Physics verdict of one bin, filled by physics/truss_replay.h.
struct BinVerification {
  Verdict verdict = Verdict::kNotRun;
  std::string reason;
  double max_displacement_mm = 0;   // largest displacement of any part
  double max_rotation_deg = 0;
  std::string first_moved_part;     // empty when none moved
  double simulated_s = 0, wall_s = 0;
};

struct TrussBin {
  int slot = 0;            // which of the job's sorting bins (0..count-1)
  std::string truss_id;
  bool complete = false;   // every part of the truss placed (or never placeable)
  std::vector<int> parts;  // indices into TrussPlan::parts, in placement order
  SideMetrics left, right;
  // Whole bin: volume utilisation over L·W·Zmax (both sides), in-bin and overall.
  double in_bin_volume_utilisation = 0;
  double overall_volume_utilisation = 0;
  BinVerification verification;
};

struct BufferEvent {
  int step = 0;            // index of the saw part being handled when it happened
  std::string part_id;
  enum class Kind { kEnter, kLeave } kind = Kind::kEnter;
  std::string reason;      // why it entered (kEnter) / which bin it left to (kLeave)
};
const char* BufferEventKindName(BufferEvent::Kind k);  // "BUFFER_ENTER", "BUFFER_LEAVE"

struct TrussPlan {
  std::string job_id;
  int64_t bin_length_mm = 0, bin_width_mm = 0;
  std::vector<PartPlacement> parts;  // one per job part, in saw order
  std::vector<TrussBin> bins;        // in order of opening
  std::vector<BufferEvent> buffer_events;
  int max_buffer_occupancy = 0;
  double runtime_s = 0;              // placement only (not the replay)
};

// Plans `job` with job.params. Never fails on a valid job: every part ends
// in a bin, in the buffer or not placed, the latter two with a reason.
// Deterministic. Thread safety: reentrant.
TrussPlan PlanTruss(const TrussJob& job);

// ---- Stability factor (§3.5.1), exposed for tests and the checker ----

// A contact rectangle under a part (its footprint intersected with a support's
// top face or the bin floor), mm.
struct Contact {
  int64_t x0, x1, y0, y1;
};
// Percentage stability factor along one axis of the part spanning [lo, hi):
// the part is split at its centroid c = (lo+hi)/2 into two quadrants; in each,
// S^Q = sum over contacts of A_i^Q · X_i^Q (A = contact area in the quadrant,
// X = distance from c to that area's centroid), normalised by the maximum
// (quadrant area) · (half length / 2) = breadth · (hi-lo)^2 / 8, which is
// eq. (5) S^Q / (L^2/8) when contacts span the breadth. Returns both
// quadrants {low side, high side}.
struct QuadrantFactors {
  double low = 0, high = 0;
  double min() const { return low < high ? low : high; }
};
QuadrantFactors StabilityFactorX(const Box& part, const std::vector<Contact>& contacts);
QuadrantFactors StabilityFactorY(const Box& part, const std::vector<Contact>& contacts);

}  // namespace palletplan::truss
