# The truss bin placer (Azam 2018): job builder, placer, metrics, JSON files.
# Links neither gRPC nor Bullet (the bin replay is physics/truss_replay).
add_library(palletplan_truss
  truss_job.cc
  truss_placer.cc
  truss_json.cc
)
add_library(palletplan::truss ALIAS palletplan_truss)
target_include_directories(palletplan_truss PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_truss
  PUBLIC absl::status absl::statusor
  PRIVATE nlohmann_json::nlohmann_json)
