# Durable jobs: the JobStore interface, the SQLite store and the JobRunner.
# No gRPC here (the RPC handlers live in server/jobs/rpc/).
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)

add_library(palletplan_jobs
  job.cc
  sqlite_job_store.cc
  job_runner.cc
)
add_library(palletplan::jobs ALIAS palletplan_jobs)
target_include_directories(palletplan_jobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_jobs
  PUBLIC absl::status absl::statusor absl::synchronization absl::time Threads::Threads
  PRIVATE SQLite::SQLite3 spdlog::spdlog nlohmann_json::nlohmann_json absl::strings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rpc/CMakeLists.txt)
  add_subdirectory(rpc)
endif()
