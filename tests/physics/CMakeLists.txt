# Physics replay tests: calibration against statics, pre-checks, determinism,
# and the stability replay tests over the stored plans in tests/data/plans/.
add_executable(physics_replay_test replay_test.cc)
target_link_libraries(physics_replay_test PRIVATE palletplan::physics GTest::gtest_main)
gtest_discover_tests(physics_replay_test DISCOVERY_TIMEOUT 60)

add_executable(physics_stability_replay_test stability_replay_test.cc)
target_link_libraries(physics_stability_replay_test PRIVATE palletplan::physics
  palletplan::convert GTest::gtest_main)
target_compile_definitions(physics_stability_replay_test PRIVATE
  PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
gtest_discover_tests(physics_stability_replay_test DISCOVERY_TIMEOUT 60)

add_executable(physics_bridge_statics_test bridge_statics_test.cc)
target_link_libraries(physics_bridge_statics_test PRIVATE palletplan::physics GTest::gtest_main)
gtest_discover_tests(physics_bridge_statics_test DISCOVERY_TIMEOUT 60)
