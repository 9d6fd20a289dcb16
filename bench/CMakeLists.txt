# Benchmark programs. Each prints its figures; docs/BENCHMARKS.md records them
# with the command that produced them.
find_package(CLI11 CONFIG REQUIRED)

add_executable(palletbench palletbench.cc)
target_link_libraries(palletbench PRIVATE palletplan::pipeline palletplan::convert
  palletplan::sequence CLI11::CLI11 absl::str_format)

add_executable(replay_bench replay_bench.cc)
target_link_libraries(replay_bench PRIVATE palletplan::physics nlohmann_json::nlohmann_json)

add_executable(sequence_bench sequence_bench.cc)
target_link_libraries(sequence_bench PRIVATE palletplan::sequence)
