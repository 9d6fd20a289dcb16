# Robot loading sequence (Pienkosz 2024): precedence graphs, Algorithm 1,
# the beam-search drop filter and ApplySequence for plans.
add_library(palletplan_sequence
  loading_sequence.cc
)
add_library(palletplan::sequence ALIAS palletplan_sequence)
target_link_libraries(palletplan_sequence PUBLIC palletplan::planner absl::strings)
