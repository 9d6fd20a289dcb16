# palletd and the libraries behind it.
#   palletplan::convert   proto <-> domain conversion, order / plan JSON files
#   palletplan::pipeline  plan -> sequence -> replay (server/pipeline.h, lead)
#   palletplan::server    the gRPC services, worker pool, ServerOptions
#   palletd               the daemon
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(palletplan_convert convert.cc plan_files.cc)
add_library(palletplan::convert ALIAS palletplan_convert)
target_include_directories(palletplan_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_convert PUBLIC
  palletplan::proto palletplan::planner absl::status absl::statusor absl::strings
  absl::str_format)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cc)
  add_library(palletplan_pipeline pipeline.cc)
  add_library(palletplan::pipeline ALIAS palletplan_pipeline)
  target_include_directories(palletplan_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(palletplan_pipeline PUBLIC palletplan::planner palletplan::physics)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/jobs/CMakeLists.txt)
  add_subdirectory(jobs)
endif()
