# Helpers of the bench tools.
add_executable(bench_csv_test csv_test.cc)
target_include_directories(bench_csv_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_csv_test PRIVATE GTest::gtest_main)
gtest_discover_tests(bench_csv_test DISCOVERY_TIMEOUT 60)
