// The option descriptor table of TrussParams (planner/option_table.h). Rows
// with in_api are the fields of palletplan.v1.TrussOptions (and palletctl
// truss's flags); the others are the bin rules a job sets in its `bins`
// (checked by BuildTrussJob with the job's own messages) and the placer's
// fixed choices. ValidateParams (truss_placer.h) checks against it.
#pragma once

#include "planner/option_table.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::truss {

const OptionTable<TrussParams>& TrussOptions();

}  // namespace palletplan::truss
