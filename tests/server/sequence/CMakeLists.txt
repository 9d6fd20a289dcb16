# SequencePlan through an in-process palletd (127.0.0.1, port 0).
if(TARGET palletplan_server)
  add_executable(sequence_service_test sequence_service_test.cc)
  target_link_libraries(sequence_service_test PRIVATE palletplan::server GTest::gtest_main)
  gtest_discover_tests(sequence_service_test TEST_PREFIX "sequence_service."
    DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
