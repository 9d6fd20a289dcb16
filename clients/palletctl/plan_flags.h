// Planner options as palletctl flags: one flag per field of
// palletplan.v1.PlanOptions (and its ReplayOptions), named after the field
// (`k_max` -> `--k-max`; units and suffixes dropped: `resolution_mm` ->
// `--resolution`, `com_margin_fraction` -> `--com-margin`, `robot_model` ->
// `--robot`). Enum flags take their names in any case, `_` for `-`. A flag given on the command line overrides the
// value in the order file's `options`; a flag not given leaves it alone.
// No range checks here: palletd validates and names the field.
//
// Used by `palletctl plan`; `submit` (jobs) can reuse it as is.
#pragma once

#include <functional>
#include <vector>

#include "CLI/CLI.hpp"
#include "palletplan/v1/pallet.pb.h"

namespace palletplan::palletctl {

class PlanFlags {
 public:
  // Adds the planner flags to `app` (group "Planner options") and the replay
  // flags (group "Replay options"). REQUIRES: called once per PlanFlags.
  void AddTo(CLI::App* app);

  // Writes the flags that were given into `options`.
  void ApplyTo(palletplan::v1::PlanOptions* options) const;

  // Only the replay flags (for `palletctl verify`), into `replay`.
  void AddReplayTo(CLI::App* app);
  void ApplyReplayTo(palletplan::v1::ReplayOptions* replay) const;

 private:
  using Applier = std::function<void(palletplan::v1::PlanOptions*)>;
  using ReplayApplier = std::function<void(palletplan::v1::ReplayOptions*)>;
  std::vector<Applier> appliers_;
  std::vector<ReplayApplier> replay_appliers_;
};

}  // namespace palletplan::palletctl
