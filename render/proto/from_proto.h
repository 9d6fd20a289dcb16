// The renderer's scenes (render/scene.h) from the API's messages: a plan
// file (palletplan.v1.Plan) with its order, a truss plan with its job. The
// edge between the wire and render/; render/ itself knows no proto.
//
// Checks what drawing relies on and nothing more: every placement's and
// part's extents finite and > 0, positions finite; errors are
// INVALID_ARGUMENT naming the field ("placements[3].size_x_mm: must be
// finite and > 0, got 0"). Millimetres are rounded to whole mm.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "palletplan/v1/pallet.pb.h"
#include "palletplan/v1/truss.pb.h"
#include "render/scene.h"

namespace palletplan::render {

// One pallet of a plan. Placements are sorted by seq (all 0 = list order),
// as the replay report indexes them (BoxMotion.index). `order`, when not
// null, gives the case types (legend) and the mass of placements that have
// none (weight_kg 0, as in plans from other planners). The replay marks are
// set when the plan has a verification with a verdict or box motions.
// `title` empty = the plan's order_id.
absl::StatusOr<PalletScene> PalletSceneFromProto(const v1::Plan& plan,
                                                 const v1::PlanPalletRequest* order = nullptr,
                                                 const std::string& title = "");

// A truss plan; `job`, when not null, gives the min-inside rule
// (bins.min_inside_fraction). Parts not in a bin are not drawn.
absl::StatusOr<TrussScene> TrussSceneFromProto(const v1::TrussPlan& plan,
                                               const v1::PlanTrussRequest* job = nullptr);

}  // namespace palletplan::render
