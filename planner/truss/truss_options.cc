#include "planner/truss/truss_options.h"

namespace palletplan::truss {
namespace {

using P = TrussParams;

OptionTable<P> MakeTable() {
  return {
      Opt<&P::web_order>("web_order", "web-order",
                         "order in which a web tries the extreme points (docs/TRUSS.md)")
          .Choices({{"stack-first", "WEB_STACK_FIRST", static_cast<int>(WebOrder::kStackFirst),
                     "stacked on webs first, then the floor at the top corner (§3.3)"},
                    {"floor-first", "WEB_FLOOR_FIRST", static_cast<int>(WebOrder::kFloorFirst),
                     "lowest spot first, then the outermost column, then the corner"}}),
      Opt<&P::chord_lane_mm>("chord_lane_mm", "chord-lane",
                             "width kept for chords at the outer edge of a half until its first "
                             "chord arrives")
          .Range(0, 100000).Unit("mm"),
      Opt<&P::buffer_capacity>("buffer_capacity", "buffer-capacity",
                               "buffer bin capacity in parts; 0 = unlimited")
          .Range(0, 1e9),
      Opt<&P::lateral_stability>("lateral_stability", "lateral-stability",
                                 "also require the stability factor across the width"),
      // The bin rules: set by the job's `bins` (BuildTrussJob), and fixed choices.
      Opt<&P::gap_mm>("gap_mm", "",
                      "clearance to every neighbouring part in the same layer (bins.gap_mm)")
          .Range(0, 100000).Unit("mm").Internal(),
      Opt<&P::min_inside_fraction>("min_inside_fraction", "",
                                   "share of a part's length inside the bin "
                                   "(bins.min_inside_fraction)")
          .Range(0, 1).LoOpen().Internal(),
      Opt<&P::max_layers>("max_layers", "",
                          "parts stacked on one another at most (bins.max_layers)")
          .Range(1, 1000).Internal(),
      Opt<&P::stability_threshold>("stability_threshold", "",
                                   "minimum stability factor S% per quadrant "
                                   "(bins.stability_threshold)")
          .Range(0, 1).Internal(),
      Opt<&P::chords_centred>("chords_centred", "", "chords are centred along the bin").Internal(),
      Opt<&P::mix_chords_and_webs>("mix_chords_and_webs", "",
                                   "chords may stack on webs and webs on chords")
          .Internal(),
  };
}

}  // namespace

const OptionTable<TrussParams>& TrussOptions() {
  static const OptionTable<TrussParams>* table = new OptionTable<TrussParams>(MakeTable());
  return *table;
}

}  // namespace palletplan::truss
