# palletd and the libraries behind it.
#   palletplan::convert   proto <-> domain conversion, order / plan JSON files
#   palletplan::pipeline  plan -> sequence -> replay (server/pipeline.h, lead)
#   palletplan::server    the gRPC services, worker pool, ServerOptions
#   palletd               the daemon
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(palletplan_convert convert.cc plan_files.cc request_checks.cc)
add_library(palletplan::convert ALIAS palletplan_convert)
target_include_directories(palletplan_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_convert PUBLIC
  palletplan::proto palletplan::planner absl::status absl::statusor absl::strings
  absl::str_format)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cc)
  add_library(palletplan_pipeline pipeline.cc)
  add_library(palletplan::pipeline ALIAS palletplan_pipeline)
  target_include_directories(palletplan_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(palletplan_pipeline PUBLIC palletplan::planner palletplan::sequence
    palletplan::physics absl::strings)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/jobs/CMakeLists.txt)
  add_subdirectory(jobs)
endif()

# The gRPC services. Needs the pipeline (lead) to link.
if(TARGET palletplan_pipeline)
  add_library(palletplan_server
    call_context.cc
    call_runner.cc
    pallet_service.cc
    plan_pallet_handler.cc
    request_log.cc
    sequence_plan_handler.cc
    server.cc
    services.cc
    truss_plan_handler.cc
    verify_plan_handler.cc
    worker_pool.cc
  )
  add_library(palletplan::server ALIAS palletplan_server)
  target_include_directories(palletplan_server PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(palletplan_server PUBLIC
    palletplan::convert palletplan::pipeline palletplan::proto
    gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog Threads::Threads)
  target_link_libraries(palletplan_server PUBLIC palletplan::jobs_rpc)

  add_executable(palletd main.cc)
  target_link_libraries(palletd PRIVATE palletplan::server CLI11::CLI11)
endif()
