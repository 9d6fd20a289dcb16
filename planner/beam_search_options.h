// The option descriptor table of BeamSearchParams (planner/option_table.h):
// every planner option of a request (palletplan.v1.PlanOptions) is one row.
// Adding a planner option = a member of BeamSearchParams with its default,
// one row here, and the proto field of the same name (docs/OPTIONS.md).
#pragma once

#include "planner/option_table.h"
#include "planner/pallet_planner.h"

namespace palletplan {

const OptionTable<BeamSearchParams>& BeamSearchOptions();

}  // namespace palletplan
