find_package(SQLite3 REQUIRED)

add_executable(jobs_test
  sqlite_job_store_test.cc
  job_runner_test.cc
)
target_link_libraries(jobs_test PRIVATE palletplan::jobs SQLite::SQLite3 absl::strings
  GTest::gmock GTest::gtest_main)
gtest_discover_tests(jobs_test TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 30)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rpc/CMakeLists.txt)
  add_subdirectory(rpc)
endif()
