# Truss placer tests: rules on hand-made cases, the independent checker, the
# saw files (copies in tests/data/truss).
add_executable(truss_tests
  truss_checker.cc
  truss_job_test.cc
  truss_stability_test.cc
  truss_placer_test.cc
  truss_saw_test.cc
)
target_include_directories(truss_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(truss_tests PRIVATE PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
target_link_libraries(truss_tests PRIVATE palletplan::truss nlohmann_json::nlohmann_json
  GTest::gtest_main)
gtest_discover_tests(truss_tests TEST_PREFIX "truss." DISCOVERY_TIMEOUT 60)

# The bin replay (physics/truss_replay), when the physics library is built.
if(TARGET palletplan_physics)
  add_executable(truss_replay_tests truss_replay_test.cc)
  target_include_directories(truss_replay_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(truss_replay_tests PRIVATE
    PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
  target_link_libraries(truss_replay_tests PRIVATE palletplan::physics palletplan::truss
    GTest::gtest_main)
  gtest_discover_tests(truss_replay_tests TEST_PREFIX "truss." DISCOVERY_TIMEOUT 60)
endif()
