// The option descriptor table of ReplayParams (planner/option_table.h): the
// one home of every replay parameter's range, unit and help. ValidateParams
// (replay.h) checks a ReplayParams against it; the API (ReplayOptions), the
// palletctl / palletbench flags and docs/OPTIONS.md are made from its rows
// with in_api set. Adding a replay option = a member of ReplayParams with its
// default, one row here, and the ReplayOptions field of the same name.
#pragma once

#include "physics/replay.h"
#include "planner/option_table.h"

namespace palletplan::physics {

const OptionTable<ReplayParams>& ReplayOptions();

}  // namespace palletplan::physics
