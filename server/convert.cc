#include "server/convert.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "planner/status.h"

namespace palletplan {
namespace {

// Largest coordinate / extent accepted in an inbound plan, mm (1 km).
constexpr double kMaxPlanCoordinateMm = 1e6;

std::string Num(double v) { return absl::StrFormat("%g", v); }

absl::Status Invalid(absl::string_view prefix, absl::string_view field, absl::string_view rule,
                     double got) {
  return absl::InvalidArgumentError(absl::StrCat(prefix, field, ": ", rule, ", got ", Num(got)));
}

// Reads optional real option `has ? value : base` and checks lo <= v <= hi
// (lo_open: lo < v).
struct RealRange {
  double lo, hi;
  bool lo_open = false;
};

absl::Status ApplyReal(bool has, double value, absl::string_view prefix, absl::string_view field,
                       RealRange range, double* out) {
  if (!has) return absl::OkStatus();
  if (!std::isfinite(value)) return Invalid(prefix, field, "must be finite", value);
  const bool low_ok = range.lo_open ? value > range.lo : value >= range.lo;
  if (!low_ok || value > range.hi) {
    return Invalid(prefix, field,
                   absl::StrCat("must be in ", range.lo_open ? "(" : "[", Num(range.lo), ", ",
                                Num(range.hi), "]"),
                   value);
  }
  *out = value;
  return absl::OkStatus();
}

// Integer option: 0 = keep `*out` (the default); otherwise clipped to [lo, hi].
void ApplyIntClipped(int32_t value, int lo, int hi, int* out) {
  if (value == 0) return;
  *out = std::clamp<int>(value, lo, hi);
}

}  // namespace

// ---------------------------------------------------------------- enums

v1::Side ToProto(Side side) {
  switch (side) {
    case Side::kLength: return v1::LENGTH;
    case Side::kWidth: return v1::WIDTH;
    case Side::kHeight: return v1::HEIGHT;
  }
  return v1::SIDE_UNSPECIFIED;
}

std::optional<Side> SideFromProto(int side) {
  switch (side) {
    case v1::LENGTH: return Side::kLength;
    case v1::WIDTH: return Side::kWidth;
    case v1::HEIGHT: return Side::kHeight;
    default: return std::nullopt;
  }
}

v1::Verdict ToProto(physics::Verdict verdict) {
  switch (verdict) {
    case physics::Verdict::kNotRun: return v1::NOT_RUN;
    case physics::Verdict::kStable: return v1::STABLE;
    case physics::Verdict::kUnstable: return v1::UNSTABLE;
  }
  return v1::NOT_RUN;
}

v1::StopReason ToProto(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return v1::STOP_NONE;
    case StopReason::kCancelled: return v1::STOP_CANCELLED;
    case StopReason::kDeadline: return v1::STOP_DEADLINE;
  }
  return v1::STOP_NONE;
}

v1::RobotModel ToProto(RobotModel model) {
  switch (model) {
    case RobotModel::kOneSided: return v1::ROBOT_ONE_SIDED;
    case RobotModel::kMultiSided: return v1::ROBOT_MULTI_SIDED;
    case RobotModel::kTopFront: return v1::ROBOT_TOP_FRONT;
  }
  return v1::ROBOT_ONE_SIDED;
}

std::optional<RobotModel> RobotModelFromProto(int model) {
  switch (model) {
    case v1::ROBOT_MODEL_UNSPECIFIED:
    case v1::ROBOT_ONE_SIDED: return RobotModel::kOneSided;
    case v1::ROBOT_MULTI_SIDED: return RobotModel::kMultiSided;
    case v1::ROBOT_TOP_FRONT: return RobotModel::kTopFront;
    default: return std::nullopt;
  }
}

v1::ApproachSide ToProto(ApproachSide side) {
  switch (side) {
    case ApproachSide::kUnknown: return v1::APPROACH_UNKNOWN;
    case ApproachSide::kFrontRight: return v1::APPROACH_FRONT_RIGHT;
    case ApproachSide::kFrontLeft: return v1::APPROACH_FRONT_LEFT;
    case ApproachSide::kBackRight: return v1::APPROACH_BACK_RIGHT;
    case ApproachSide::kBackLeft: return v1::APPROACH_BACK_LEFT;
    case ApproachSide::kFront: return v1::APPROACH_FRONT;
  }
  return v1::APPROACH_UNKNOWN;
}

namespace {
ApproachSide ApproachFromProto(int a) {
  switch (a) {
    case v1::APPROACH_FRONT_RIGHT: return ApproachSide::kFrontRight;
    case v1::APPROACH_FRONT_LEFT: return ApproachSide::kFrontLeft;
    case v1::APPROACH_BACK_RIGHT: return ApproachSide::kBackRight;
    case v1::APPROACH_BACK_LEFT: return ApproachSide::kBackLeft;
    case v1::APPROACH_FRONT: return ApproachSide::kFront;
    default: return ApproachSide::kUnknown;
  }
}
StopReason StopReasonFromProto(int r) {
  switch (r) {
    case v1::STOP_CANCELLED: return StopReason::kCancelled;
    case v1::STOP_DEADLINE: return StopReason::kDeadline;
    default: return StopReason::kNone;
  }
}
physics::Verdict VerdictFromProto(int v) {
  switch (v) {
    case v1::STABLE: return physics::Verdict::kStable;
    case v1::UNSTABLE: return physics::Verdict::kUnstable;
    default: return physics::Verdict::kNotRun;
  }
}
}  // namespace

// ---------------------------------------------------------------- order

RawPallet FromProto(const v1::Pallet& pallet) {
  RawPallet raw;
  raw.length_mm = pallet.length_mm();
  raw.width_mm = pallet.width_mm();
  raw.max_load_height_mm = pallet.max_load_height_mm();
  raw.max_load_weight_kg = pallet.max_load_weight_kg();
  return raw;
}

RawOrder FromProto(const v1::PlanPalletRequest& request) {
  RawOrder raw;
  raw.order_id = request.order_id();
  raw.pallet = FromProto(request.pallet());
  raw.items.reserve(request.items_size());
  for (const v1::Item& item : request.items()) {
    RawItem& r = raw.items.emplace_back();
    r.sku = item.sku();
    r.length_mm = item.length_mm();
    r.width_mm = item.width_mm();
    r.height_mm = item.height_mm();
    r.weight_kg = item.weight_kg();
    r.quantity = item.quantity();
    r.max_load_on_top_kg = item.max_load_on_top_kg();
    for (int up : item.allowed_up()) r.allowed_up.push_back(SideFromProto(up));
  }
  return raw;
}

// ---------------------------------------------------------------- options

absl::StatusOr<physics::ReplayParams> FromProto(const v1::ReplayOptions& o,
                                                const physics::ReplayParams& base,
                                                absl::string_view prefix) {
  physics::ReplayParams p = base;
  const std::string pre = prefix.empty() ? "" : absl::StrCat(prefix, ".");
  RETURN_IF_ERROR(ApplyReal(o.has_friction(), o.friction(), pre, "friction", {0, 2, true},
                            &p.friction));
  RETURN_IF_ERROR(ApplyReal(o.has_time_step_s(), o.time_step_s(), pre, "time_step_s",
                            {0, 0.02}, &p.time_step_s));
  if (o.has_solver_iterations()) p.solver_iterations = std::clamp(o.solver_iterations(), 1, 1000);
  RETURN_IF_ERROR(ApplyReal(o.has_settle_per_box_s(), o.settle_per_box_s(), pre,
                            "settle_per_box_s", {0, 10}, &p.settle_per_box_s));
  RETURN_IF_ERROR(ApplyReal(o.has_final_settle_s(), o.final_settle_s(), pre, "final_settle_s",
                            {0, 60}, &p.final_settle_s));
  RETURN_IF_ERROR(ApplyReal(o.has_max_displacement_mm(), o.max_displacement_mm(), pre,
                            "max_displacement_mm", {0, 1e6, true}, &p.max_displacement_mm));
  RETURN_IF_ERROR(ApplyReal(o.has_max_rotation_deg(), o.max_rotation_deg(), pre,
                            "max_rotation_deg", {0, 180, true}, &p.max_rotation_deg));
  if (o.has_transport_test()) p.transport_test = o.transport_test();
  RETURN_IF_ERROR(ApplyReal(o.has_transport_max_g(), o.transport_max_g(), pre, "transport_max_g",
                            {0, 2}, &p.transport_max_g));
  RETURN_IF_ERROR(ApplyReal(o.has_transport_step_g(), o.transport_step_g(), pre,
                            "transport_step_g", {0, 2, true}, &p.transport_step_g));
  RETURN_IF_ERROR(ApplyReal(o.has_transport_hold_s(), o.transport_hold_s(), pre,
                            "transport_hold_s", {0, 10, true}, &p.transport_hold_s));
  if (o.has_transport_step_g() && p.transport_test && p.transport_max_g > 0 &&
      p.transport_step_g > p.transport_max_g) {
    return absl::InvalidArgumentError(
        absl::StrCat(pre, "transport_step_g: must be <= transport_max_g (", p.transport_max_g,
                     "), got ", p.transport_step_g));
  }
  // The default step under a smaller maximum: one level, the maximum.
  p.transport_step_g = std::min(p.transport_step_g, std::max(p.transport_max_g, 1e-3));
  return p;
}

absl::StatusOr<RequestOptions> FromProto(const v1::PlanOptions& o, const PipelineOptions& base) {
  RequestOptions out;
  out.pipeline = base;
  BeamSearchParams& b = out.pipeline.beam;
  constexpr int kMaxK = 200;
  ApplyIntClipped(o.k_max(), 1, kMaxK, &b.k_max);
  ApplyIntClipped(o.k_step(), 1, std::max(1, b.k_max), &b.k_step);
  if (o.k_fixed() != 0) b.k_fixed = std::clamp(o.k_fixed(), 0, kMaxK);
  ApplyIntClipped(o.resolution_mm(), 1, 100, &b.resolution_mm);
  ApplyIntClipped(o.height_tolerance_mm(), 1, 100, &b.height_tolerance_mm);

  constexpr absl::string_view kPre = "options.";
  constexpr RealRange kWeight{0, 1e6};
  RETURN_IF_ERROR(ApplyReal(o.has_w_base_supports(), o.w_base_supports(), kPre,
                            "w_base_supports", kWeight, &b.w_base_supports));
  RETURN_IF_ERROR(ApplyReal(o.has_w_sides_supported(), o.w_sides_supported(), kPre,
                            "w_sides_supported", kWeight, &b.w_sides_supported));
  RETURN_IF_ERROR(ApplyReal(o.has_w_surface_support(), o.w_surface_support(), kPre,
                            "w_surface_support", kWeight, &b.w_surface_support));
  RETURN_IF_ERROR(ApplyReal(o.has_w_base_height(), o.w_base_height(), kPre, "w_base_height",
                            kWeight, &b.w_base_height));
  RETURN_IF_ERROR(
      ApplyReal(o.has_w_volume(), o.w_volume(), kPre, "w_volume", kWeight, &b.w_volume));
  RETURN_IF_ERROR(ApplyReal(o.has_base_support_min_fraction(), o.base_support_min_fraction(),
                            kPre, "base_support_min_fraction", {0, 1},
                            &b.base_support_min_fraction));
  RETURN_IF_ERROR(
      ApplyReal(o.has_w_density(), o.w_density(), kPre, "w_density", kWeight, &b.w_density));
  RETURN_IF_ERROR(ApplyReal(o.has_support_divisor(), o.support_divisor(), kPre,
                            "support_divisor", {0, 1e6, true}, &b.support_divisor));
  // Upper bound is open in the contract ([0, 0.5)); 0.4999 is as far as it goes.
  RETURN_IF_ERROR(ApplyReal(o.has_com_margin_fraction(), o.com_margin_fraction(), kPre,
                            "com_margin_fraction", {0, 0.4999}, &b.com_margin_fraction));
  RETURN_IF_ERROR(ApplyReal(o.has_min_base_support_fraction(), o.min_base_support_fraction(),
                            kPre, "min_base_support_fraction", {0, 1},
                            &b.min_base_support_fraction));

  double time_limit_s = 0;
  RETURN_IF_ERROR(ApplyReal(true, o.time_limit_s(), kPre, "time_limit_s", {0, 86400},
                            &time_limit_s));
  if (time_limit_s > 0) {
    out.time_limit = std::chrono::milliseconds(
        std::max<int64_t>(1, static_cast<int64_t>(std::llround(time_limit_s * 1000))));
  }
  if (o.has_verify()) out.pipeline.verify = o.verify();
  if (o.has_replan_unstable() && !o.replan_unstable()) out.pipeline.unstable_retries.clear();
  const std::optional<RobotModel> robot = RobotModelFromProto(o.robot_model());
  if (!robot) return Invalid("", "options.robot_model", "unknown robot model", o.robot_model());
  out.pipeline.robot = *robot;
  out.pipeline.robot_constraint = o.robot_constraint();
  switch (o.density_bounds()) {
    case v1::DENSITY_BOUNDS_UNSPECIFIED:
    case v1::DENSITY_BOUNDS_STACK: b.density_bounds = DensityBounds::kStack; break;
    case v1::DENSITY_BOUNDS_PALLET: b.density_bounds = DensityBounds::kPallet; break;
    default:
      return Invalid("", "options.density_bounds", "unknown density bounds", o.density_bounds());
  }
  switch (o.local_candidates()) {
    case v1::LOCAL_CANDIDATES_UNSPECIFIED:
    case v1::LOCAL_CANDIDATES_PER_STATE: b.local_candidates = LocalCandidates::kPerState; break;
    case v1::LOCAL_CANDIDATES_PER_MAP: b.local_candidates = LocalCandidates::kPerMap; break;
    default:
      return Invalid("", "options.local_candidates", "unknown local candidates",
                     o.local_candidates());
  }
  switch (o.sweep_choice()) {
    case v1::SWEEP_CHOICE_UNSPECIFIED:
    case v1::SWEEP_CHOICE_GLOBAL_SCORE: b.sweep_choice = SweepChoice::kGlobalScore; break;
    case v1::SWEEP_CHOICE_VOLUME: b.sweep_choice = SweepChoice::kVolume; break;
    default:
      return Invalid("", "options.sweep_choice", "unknown sweep choice", o.sweep_choice());
  }
  if (o.has_replay()) {
    ASSIGN_OR_RETURN(out.pipeline.replay, FromProto(o.replay(), out.pipeline.replay));
  }
  out.pipeline.beam = SanitizeParams(out.pipeline.beam);
  return out;
}

// ---------------------------------------------------------------- plan out

v1::Pallet ToProto(const Pallet& pallet) {
  v1::Pallet p;
  p.set_length_mm(static_cast<double>(pallet.length_mm));
  p.set_width_mm(static_cast<double>(pallet.width_mm));
  p.set_max_load_height_mm(static_cast<double>(pallet.max_load_height_mm));
  p.set_max_load_weight_kg(static_cast<double>(pallet.max_load_weight_g) / 1000.0);
  return p;
}

v1::Verification ToProto(const physics::StabilityReport& r) {
  v1::Verification v;
  v.set_verdict(ToProto(r.verdict));
  v.set_reason(r.reason);
  v.set_first_moved_index(r.first_moved_index);
  v.set_first_moved_step(r.first_moved_step);
  v.set_max_displacement_mm(r.max_displacement_mm);
  v.set_max_rotation_deg(r.max_rotation_deg);
  v.set_simulated_s(r.simulated_s);
  v.set_wall_s(r.wall_s);
  for (const physics::BoxMotion& m : r.boxes) {
    v1::BoxMotion* b = v.add_boxes();
    b->set_index(m.index);
    b->set_id(m.id);
    b->set_displacement_mm(m.displacement_mm);
    b->set_rotation_deg(m.rotation_deg);
    b->set_moved(m.moved);
    b->set_fell(m.fell);
  }
  for (const physics::TransportResult& t : r.transport) {
    v1::TransportResult* out = v.add_transport();
    out->set_direction(t.direction);
    out->set_held_g(t.held_g);
    out->set_reason(t.reason);
  }
  v.set_stopped(ToProto(r.stopped));
  v.set_steps(r.steps);
  v.set_time_step_s(r.time_step_s);
  v.set_transport_simulated_s(r.transport_simulated_s);
  return v;
}

v1::Plan ToProto(const Plan& plan, const physics::StabilityReport& report) {
  v1::Plan p;
  p.set_order_id(plan.order_id);
  *p.mutable_pallet() = ToProto(plan.pallet);
  for (const Placement& pl : plan.placements) {
    v1::Placement* o = p.add_placements();
    o->set_seq(pl.seq);
    o->set_sku(pl.sku);
    o->set_x_mm(static_cast<double>(pl.box.x));
    o->set_y_mm(static_cast<double>(pl.box.y));
    o->set_z_mm(static_cast<double>(pl.box.z));
    o->set_size_x_mm(static_cast<double>(pl.box.size_x));
    o->set_size_y_mm(static_cast<double>(pl.box.size_y));
    o->set_size_z_mm(static_cast<double>(pl.box.size_z));
    o->set_up(ToProto(pl.up));
    o->set_turned(pl.turned);
    o->set_weight_kg(static_cast<double>(pl.weight_g) / 1000.0);
    o->set_approach(ToProto(pl.approach));
  }
  for (const Unplaced& u : plan.unplaced) {
    v1::Unplaced* o = p.add_unplaced();
    o->set_sku(u.sku);
    o->set_quantity(static_cast<int32_t>(std::min<int64_t>(u.quantity, INT32_MAX)));
    o->set_reason(u.reason);
  }
  v1::Metrics* m = p.mutable_metrics();
  m->set_boxes_ordered(static_cast<int32_t>(plan.metrics.boxes_ordered));
  m->set_boxes_stacked(static_cast<int32_t>(plan.metrics.boxes_stacked));
  m->set_stack_density(plan.metrics.stack_density);
  m->set_avg_box_support(plan.metrics.avg_box_support);
  m->set_avg_face_contacts(plan.metrics.avg_face_contacts);
  m->set_runtime_s(plan.metrics.runtime_s);
  m->set_best_k(plan.best_k);
  m->set_stopped(ToProto(plan.stopped));
  *p.mutable_verification() = ToProto(report);
  p.set_robot_model(ToProto(plan.robot));
  p.set_robot_packable(plan.robot_packable);
  p.set_sequence_note(plan.sequence_note);
  p.mutable_verification()->set_attempts(plan.attempts);
  p.mutable_verification()->set_retry_note(plan.retry_note);
  return p;
}

v1::Plan ToProto(const VerifiedPlan& verified) {
  v1::Plan p = ToProto(verified.plan, verified.report);
  p.mutable_verification()->set_not_requested(verified.not_requested);
  return p;
}

// ---------------------------------------------------------------- plan in

physics::StabilityReport FromProto(const v1::Verification& v) {
  physics::StabilityReport r;
  r.verdict = VerdictFromProto(v.verdict());
  r.reason = v.reason();
  r.first_moved_index = v.first_moved_index();
  r.first_moved_step = v.first_moved_step();
  r.max_displacement_mm = v.max_displacement_mm();
  r.max_rotation_deg = v.max_rotation_deg();
  r.simulated_s = v.simulated_s();
  r.wall_s = v.wall_s();
  for (const v1::BoxMotion& b : v.boxes()) {
    physics::BoxMotion& m = r.boxes.emplace_back();
    m.index = b.index();
    m.id = b.id();
    m.displacement_mm = b.displacement_mm();
    m.rotation_deg = b.rotation_deg();
    m.moved = b.moved();
    m.fell = b.fell();
  }
  for (const v1::TransportResult& t : v.transport()) {
    r.transport.push_back({t.direction(), t.held_g(), t.reason()});
  }
  r.stopped = StopReasonFromProto(v.stopped());
  r.steps = v.steps();
  r.time_step_s = v.time_step_s();
  r.transport_simulated_s = v.transport_simulated_s();
  return r;
}

namespace {

// Rounds a coordinate or extent of an inbound plan to whole mm.
absl::StatusOr<int64_t> PlanMm(double v, const std::string& field, bool positive) {
  if (!std::isfinite(v)) return Invalid("", field, "must be finite", v);
  if (std::fabs(v) > kMaxPlanCoordinateMm) {
    return Invalid("", field, absl::StrCat("must be within ±", Num(kMaxPlanCoordinateMm)), v);
  }
  const int64_t mm = std::llround(v);
  if (positive && mm < 1) return Invalid("", field, "must be >= 1 mm", v);
  return mm;
}

// The pallet side of a plan, compared with the order's (rounded down as
// BuildOrder does).
absl::Status CheckSameSide(double plan_mm, int64_t order_mm, const std::string& field) {
  if (!std::isfinite(plan_mm) || static_cast<int64_t>(std::floor(plan_mm)) != order_mm) {
    return Invalid("", field, absl::StrCat("must match the order's ", order_mm), plan_mm);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Plan> FromProto(const v1::Plan& in, const Order& order, absl::string_view prefix) {
  const std::string pre(prefix);
  Plan plan;
  plan.order_id = in.order_id().empty() ? order.order_id : in.order_id();
  plan.pallet = order.pallet;
  if (in.has_pallet() && in.pallet().length_mm() != 0) {
    RETURN_IF_ERROR(CheckSameSide(in.pallet().length_mm(), order.pallet.length_mm,
                                  pre + "pallet.length_mm"));
    RETURN_IF_ERROR(
        CheckSameSide(in.pallet().width_mm(), order.pallet.width_mm, pre + "pallet.width_mm"));
  }

  std::map<std::string, int, std::less<>> by_sku;
  for (size_t i = 0; i < order.case_types.size(); ++i) {
    by_sku.emplace(order.case_types[i].sku, static_cast<int>(i));
  }

  const int n = in.placements_size();
  bool any_seq = false;
  for (const v1::Placement& p : in.placements()) any_seq |= p.seq() != 0;
  std::vector<bool> seq_seen(n + 1, false);

  plan.placements.reserve(n);
  for (int i = 0; i < n; ++i) {
    const v1::Placement& p = in.placements(i);
    const std::string f = absl::StrCat(pre, "placements[", i, "]");
    auto it = by_sku.find(p.sku());
    if (it == by_sku.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat(f, ".sku: unknown sku \"", p.sku(), "\" (not in the order)"));
    }
    const CaseType& c = order.case_types[it->second];
    Placement out;
    out.case_type = it->second;
    out.sku = c.sku;
    out.weight_g = c.weight_g;
    ASSIGN_OR_RETURN(out.box.x, PlanMm(p.x_mm(), f + ".x_mm", false));
    ASSIGN_OR_RETURN(out.box.y, PlanMm(p.y_mm(), f + ".y_mm", false));
    ASSIGN_OR_RETURN(out.box.z, PlanMm(p.z_mm(), f + ".z_mm", false));
    ASSIGN_OR_RETURN(out.box.size_x, PlanMm(p.size_x_mm(), f + ".size_x_mm", true));
    ASSIGN_OR_RETURN(out.box.size_y, PlanMm(p.size_y_mm(), f + ".size_y_mm", true));
    ASSIGN_OR_RETURN(out.box.size_z, PlanMm(p.size_z_mm(), f + ".size_z_mm", true));

    // Orientation: the given `up`, or the first side (HEIGHT, LENGTH, WIDTH)
    // whose upright size matches the extents within 1 mm.
    auto near = [](int64_t a, int64_t b) { return std::llabs(a - b) <= 1; };
    std::vector<Side> candidates;
    if (p.up() != v1::SIDE_UNSPECIFIED) {
      std::optional<Side> up = SideFromProto(p.up());
      if (!up) return Invalid("", f + ".up", "unknown side", p.up());
      candidates = {*up};
    } else {
      candidates = {Side::kHeight, Side::kLength, Side::kWidth};
    }
    bool matched = false;
    for (Side up : candidates) {
      const UprightSize s = SizeWithUp(c, up);
      if (!near(out.box.size_z, s.h)) continue;
      if (near(out.box.size_x, s.a) && near(out.box.size_y, s.b)) {
        out.up = up, out.turned = false, matched = true;
      } else if (near(out.box.size_x, s.b) && near(out.box.size_y, s.a)) {
        out.up = up, out.turned = true, matched = true;
      }
      if (matched) break;
    }
    if (!matched) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: extents %dx%dx%d mm match no orientation of sku \"%s\" (%dx%dx%d mm)%s", f,
          out.box.size_x, out.box.size_y, out.box.size_z, c.sku, c.length_mm, c.width_mm,
          c.height_mm,
          p.up() != v1::SIDE_UNSPECIFIED ? absl::StrCat(" with ", SideName(out.up), " up")
                                         : ""));
    }

    if (any_seq) {
      if (p.seq() < 1 || p.seq() > n) {
        return Invalid("", f + ".seq", absl::StrCat("must be in [1, ", n, "]"), p.seq());
      }
      if (seq_seen[p.seq()]) {
        return Invalid("", f + ".seq", "must be unique", p.seq());
      }
      seq_seen[p.seq()] = true;
      out.seq = p.seq();
    } else {
      out.seq = i + 1;
    }
    out.approach = ApproachFromProto(p.approach());
    plan.placements.push_back(std::move(out));
  }
  std::sort(plan.placements.begin(), plan.placements.end(),
            [](const Placement& a, const Placement& b) { return a.seq < b.seq; });

  for (const v1::Unplaced& u : in.unplaced()) {
    plan.unplaced.push_back({u.sku(), u.quantity(), u.reason()});
  }
  plan.robot = RobotModelFromProto(in.robot_model()).value_or(RobotModel::kOneSided);
  plan.robot_packable = in.robot_packable();
  plan.sequence_note = in.sequence_note();
  plan.metrics.boxes_ordered = order.total_boxes();
  plan.metrics.boxes_stacked = n;
  if (in.has_metrics()) {
    plan.metrics.stack_density = in.metrics().stack_density();
    plan.metrics.avg_box_support = in.metrics().avg_box_support();
    plan.metrics.avg_face_contacts = in.metrics().avg_face_contacts();
    plan.metrics.runtime_s = in.metrics().runtime_s();
    plan.best_k = in.metrics().best_k();
    plan.stopped = StopReasonFromProto(in.metrics().stopped());
  }
  return plan;
}

}  // namespace palletplan
