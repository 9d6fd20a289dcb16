// Conversion between palletplan.v1 truss.proto and the truss domain
// (planner/truss/truss_placer.h). Pure functions.
#pragma once

#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "palletplan/v1/truss.pb.h"
#include "planner/truss/truss_placer.h"

namespace palletplan {

// 1:1 copy of the job fields (no validation: BuildTrussJob does it); an
// UNSPECIFIED or unknown side / role becomes std::nullopt so the builder
// names the part.
truss::RawTrussJob FromProto(const v1::PlanTrussRequest& request);
// A side or role given as a number that names no value (gRPC clients can
// send any number), which BuildTrussJob would call missing: INVALID_ARGUMENT
// naming the part ("parts[2] (T1-RCT1).side: unknown value 7 ...").
absl::Status CheckTrussEnumNumbers(const v1::PlanTrussRequest& request);
// A part's side and role; nullopt for UNSPECIFIED and unknown values.
std::optional<truss::PartSide> TrussSideFromProto(v1::TrussSide side);
std::optional<truss::PartRole> TrussRoleFromProto(v1::TrussRole role);
// Options over `base` by the truss option table (truss_options.h). Errors:
// INVALID_ARGUMENT "options.chord_lane_mm: must be in [0, 100000], got -1".
absl::StatusOr<truss::TrussParams> FromProto(const v1::TrussOptions& options,
                                             const truss::TrussParams& base = {});
// The FORMATS.md truss plan.
v1::TrussPlan ToProto(const truss::TrussJob& job, const truss::TrussPlan& plan);

}  // namespace palletplan
