find_package(SQLite3 REQUIRED)
palletplan_test(jobs_test SOURCES sqlite_job_store_test.cc job_runner_test.cc
  LINK palletplan::jobs SQLite::SQLite3 absl::strings GTest::gmock
  DISCOVER TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 30)
