# The truss bin placer (Azam 2018): job builder, placer, metrics, JSON files.
# Links neither gRPC nor Bullet (the bin replay is physics/truss_replay).
palletplan_library(palletplan_truss DIR planner/truss
  SOURCES truss_job.cc truss_placer.cc truss_json.cc truss_options.cc
  PUBLIC palletplan::planner absl::status absl::statusor
  PRIVATE nlohmann_json::nlohmann_json)
