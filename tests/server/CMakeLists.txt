# Tests of server/: conversion, plan files, and palletd end to end.
add_executable(server_convert_test convert_test.cc plan_files_test.cc)
target_link_libraries(server_convert_test PRIVATE
  palletplan::convert nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(server_convert_test PRIVATE
  PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
gtest_discover_tests(server_convert_test)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/jobs/CMakeLists.txt)
  add_subdirectory(jobs)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/truss/CMakeLists.txt)
  add_subdirectory(truss)
endif()
