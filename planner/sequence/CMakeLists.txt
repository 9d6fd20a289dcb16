# Robot loading sequence (Pienkosz 2024): precedence graphs, Algorithm 1,
# the beam-search drop filter and ApplySequence for plans.
palletplan_library(palletplan_sequence DIR planner/sequence
  SOURCES loading_sequence.cc
  PUBLIC palletplan::planner absl::statusor
  PRIVATE absl::strings)
