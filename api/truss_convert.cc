#include "api/truss_convert.h"

#include <string>

#include "api/convert.h"
#include "api/option_proto.h"
#include "planner/truss/truss_options.h"

namespace palletplan {

std::optional<truss::PartSide> TrussSideFromProto(v1::TrussSide s) {
  switch (s) {
    case v1::LEFT: return truss::PartSide::kLeft;
    case v1::RIGHT: return truss::PartSide::kRight;
    default: return std::nullopt;
  }
}

std::optional<truss::PartRole> TrussRoleFromProto(v1::TrussRole r) {
  switch (r) {
    case v1::TOP_CHORD: return truss::PartRole::kTopChord;
    case v1::BOTTOM_CHORD: return truss::PartRole::kBottomChord;
    case v1::WEB_MIDDLE: return truss::PartRole::kWebMiddle;
    case v1::WEB_SIDE: return truss::PartRole::kWebSide;
    default: return std::nullopt;
  }
}

absl::Status CheckTrussEnumNumbers(const v1::PlanTrussRequest& request) {
  for (int i = 0; i < request.parts_size(); ++i) {
    const v1::TrussPart& p = request.parts(i);
    auto name = [&] {
      return "parts[" + std::to_string(i) + "]" +
             (p.part_id().empty() ? std::string() : " (" + p.part_id() + ")");
    };
    if (p.side() != v1::TRUSS_SIDE_UNSPECIFIED && !TrussSideFromProto(p.side())) {
      return absl::InvalidArgumentError(name() + ".side: unknown value " +
                                        std::to_string(p.side()) + " (must be LEFT or RIGHT)");
    }
    if (p.role() != v1::TRUSS_ROLE_UNSPECIFIED && !TrussRoleFromProto(p.role())) {
      return absl::InvalidArgumentError(
          name() + ".role: unknown value " + std::to_string(p.role()) +
          " (must be TOP_CHORD, BOTTOM_CHORD, WEB_MIDDLE or WEB_SIDE)");
    }
  }
  return absl::OkStatus();
}

namespace {

v1::TrussSide ToProto(truss::PartSide s) {
  return s == truss::PartSide::kLeft ? v1::LEFT : v1::RIGHT;
}

v1::TrussRole ToProto(truss::PartRole r) {
  switch (r) {
    case truss::PartRole::kTopChord: return v1::TOP_CHORD;
    case truss::PartRole::kBottomChord: return v1::BOTTOM_CHORD;
    case truss::PartRole::kWebMiddle: return v1::WEB_MIDDLE;
    case truss::PartRole::kWebSide: return v1::WEB_SIDE;
  }
  return v1::TRUSS_ROLE_UNSPECIFIED;
}

v1::TrussPartStatus ToProto(truss::PartStatus s) {
  switch (s) {
    case truss::PartStatus::kInBin: return v1::IN_BIN;
    case truss::PartStatus::kInBuffer: return v1::IN_BUFFER;
    case truss::PartStatus::kNotPlaced: return v1::NOT_PLACED;
  }
  return v1::TRUSS_PART_STATUS_UNSPECIFIED;
}

void ToProto(const truss::SideMetrics& m, v1::TrussSideMetrics* out) {
  out->set_parts(m.parts);
  out->set_z_max_mm(static_cast<double>(m.z_max_mm));
  out->set_in_bin_volume_utilisation(m.in_bin_volume_utilisation);
  out->set_overall_volume_utilisation(m.overall_volume_utilisation);
  out->set_in_bin_packing_density(m.in_bin_packing_density);
  out->set_overall_packing_density(m.overall_packing_density);
}

}  // namespace

truss::RawTrussJob FromProto(const v1::PlanTrussRequest& request) {
  truss::RawTrussJob raw;
  raw.job_id = request.job_id();
  const v1::TrussBins& b = request.bins();
  raw.bins.count = b.count();
  raw.bins.length_mm = b.length_mm();
  raw.bins.width_mm = b.width_mm();
  if (b.has_max_layers()) raw.bins.max_layers = b.max_layers();
  if (b.has_gap_mm()) raw.bins.gap_mm = b.gap_mm();
  if (b.has_min_inside_fraction()) raw.bins.min_inside_fraction = b.min_inside_fraction();
  if (b.has_stability_threshold()) raw.bins.stability_threshold = b.stability_threshold();
  raw.truss_ids.assign(request.truss_ids().begin(), request.truss_ids().end());
  for (const v1::TrussPart& p : request.parts()) {
    truss::RawTrussPart r;
    r.part_id = p.part_id();
    r.truss_id = p.truss_id();
    r.label = p.label();
    r.side = TrussSideFromProto(p.side());
    r.role = TrussRoleFromProto(p.role());
    r.length_mm = p.length_mm();
    r.width_mm = p.width_mm();
    r.thickness_mm = p.thickness_mm();
    r.weight_kg = p.weight_kg();
    raw.parts.push_back(std::move(r));
  }
  return raw;
}

absl::StatusOr<truss::TrussParams> FromProto(const v1::TrussOptions& options,
                                             const truss::TrussParams& base) {
  truss::TrussParams p = base;
  if (absl::Status s = ApplyProtoOptions(options, truss::TrussOptions(), "options.", &p); !s.ok())
    return s;
  return p;
}

v1::TrussPlan ToProto(const truss::TrussJob& job, const truss::TrussPlan& plan) {
  v1::TrussPlan out;
  out.set_job_id(plan.job_id);
  out.set_bin_length_mm(static_cast<double>(plan.bin_length_mm));
  out.set_bin_width_mm(static_cast<double>(plan.bin_width_mm));
  for (const truss::PartPlacement& p : plan.parts) {
    const truss::TrussPart& part = job.parts[p.part_index];
    v1::TrussPartPlacement* o = out.add_parts();
    o->set_part_id(p.part_id);
    o->set_truss_id(part.truss_id);
    o->set_label(part.label);
    o->set_side(ToProto(part.side));
    o->set_role(ToProto(part.role));
    o->set_status(ToProto(p.status));
    o->set_bin(p.bin);
    o->set_seq(p.seq);
    if (p.status == truss::PartStatus::kInBin) {
      o->set_x_mm(static_cast<double>(p.box.x));
      o->set_y_mm(static_cast<double>(p.box.y));
      o->set_z_mm(static_cast<double>(p.box.z));
      o->set_size_x_mm(static_cast<double>(p.box.size_x));
      o->set_size_y_mm(static_cast<double>(p.box.size_y));
      o->set_size_z_mm(static_cast<double>(p.box.size_z));
      o->set_layer(p.layer);
      o->set_stability_x(p.stability_x);
      o->set_stability_y(p.stability_y);
    }
    o->set_reason(p.reason);
  }
  for (size_t b = 0; b < plan.bins.size(); ++b) {
    const truss::TrussBin& bin = plan.bins[b];
    v1::TrussBin* o = out.add_bins();
    o->set_bin(static_cast<int>(b));
    o->set_slot(bin.slot);
    o->set_truss_id(bin.truss_id);
    o->set_complete(bin.complete);
    for (int i : bin.parts) o->add_parts(plan.parts[i].part_id);
    ToProto(bin.left, o->mutable_left());
    ToProto(bin.right, o->mutable_right());
    o->set_in_bin_volume_utilisation(bin.in_bin_volume_utilisation);
    o->set_overall_volume_utilisation(bin.overall_volume_utilisation);
    const truss::BinVerification& v = bin.verification;
    v1::TrussBinVerification* ov = o->mutable_verification();
    ov->set_verdict(ToProto(v.verdict));
    ov->set_reason(v.reason);
    ov->set_max_displacement_mm(v.max_displacement_mm);
    ov->set_max_rotation_deg(v.max_rotation_deg);
    ov->set_first_moved_part(v.first_moved_part);
    ov->set_simulated_s(v.simulated_s);
    ov->set_wall_s(v.wall_s);
  }
  for (const truss::BufferEvent& e : plan.buffer_events) {
    v1::TrussBufferEvent* o = out.add_buffer_events();
    o->set_step(e.step);
    o->set_part_id(e.part_id);
    o->set_kind(e.kind == truss::BufferEvent::Kind::kEnter ? v1::BUFFER_ENTER : v1::BUFFER_LEAVE);
    o->set_reason(e.reason);
  }
  out.set_max_buffer_occupancy(plan.max_buffer_occupancy);
  out.set_runtime_s(plan.runtime_s);
  return out;
}

}  // namespace palletplan
