# Benchmark programs. Each prints its figures; docs/BENCHMARKS.md records them
# with the command that produced them.
find_package(CLI11 CONFIG REQUIRED)

add_executable(palletbench palletbench.cc)
target_link_libraries(palletbench PRIVATE palletplan::pipeline palletplan::convert
  palletplan::sequence CLI11::CLI11 absl::str_format)
target_link_libraries(palletbench PRIVATE palletplan_truss_run)  # truss jobs

add_executable(replay_bench replay_bench.cc)
target_link_libraries(replay_bench PRIVATE palletplan::physics palletplan::convert)

add_executable(sequence_bench sequence_bench.cc)
target_link_libraries(sequence_bench PRIVATE palletplan::sequence)

add_executable(sequence_packability sequence_packability.cc)
target_link_libraries(sequence_packability PRIVATE palletplan::sequence nlohmann_json::nlohmann_json)

# Service load: concurrent PlanPallet clients against a palletd it starts.
if(TARGET palletd)
  find_package(gRPC CONFIG REQUIRED)
  add_executable(load_bench load_bench.cc)
  target_link_libraries(load_bench PRIVATE palletplan::convert palletplan::proto gRPC::grpc++
    CLI11::CLI11)
  target_compile_definitions(load_bench PRIVATE PALLETD_PATH="$<TARGET_FILE:palletd>")
  add_dependencies(load_bench palletd)
endif()

# Truss jobs: the placer + bin replay (also used by palletbench for truss files).
add_library(palletplan_truss_run STATIC truss_run.cc)
target_include_directories(palletplan_truss_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_truss_run PUBLIC palletplan::truss palletplan::physics
  PRIVATE absl::str_format)
add_executable(truss_bench truss_bench.cc)
target_link_libraries(truss_bench PRIVATE palletplan_truss_run CLI11::CLI11)

# Durable jobs: submit latency and sustained jobs/s (in-process JobService).
if(TARGET palletplan_jobs_rpc)
  add_executable(jobs_bench jobs_bench.cc)
  target_link_libraries(jobs_bench PRIVATE palletplan::jobs_rpc CLI11::CLI11)
endif()

# Pictures: SVG / PNG / HTML render times and the page's open time in
# headless chromium.
if(TARGET palletplan::render_proto)
  add_executable(render_bench render_bench.cc)
  target_link_libraries(render_bench PRIVATE palletplan::render_proto palletplan::convert
    palletplan::headless_chromium CLI11::CLI11)
endif()
