# JobService over gRPC (in-process server, port 0) and the crash test
# against a real palletd subprocess.
palletplan_test(jobs_rpc_test SOURCES job_service_test.cc
  LINK palletplan::server nlohmann_json::nlohmann_json GTest::gmock
  DISCOVER TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 30)
target_compile_definitions(jobs_rpc_test PRIVATE TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

find_package(SQLite3 REQUIRED)
palletplan_test(jobs_crash_test SOURCES jobs_crash_test.cc
  LINK palletplan::proto palletplan::jobs SQLite::SQLite3 absl::strings
  DISCOVER TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
target_compile_definitions(jobs_crash_test PRIVATE PALLETD_PATH="$<TARGET_FILE:palletd>")
add_dependencies(jobs_crash_test palletd)
