# PlanTruss through palletd (needs the server library).
if(TARGET palletplan_server)
  add_executable(truss_service_test truss_service_test.cc)
  target_link_libraries(truss_service_test PRIVATE palletplan::server palletplan::truss
    GTest::gtest_main)
  target_compile_definitions(truss_service_test PRIVATE
    PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
  gtest_discover_tests(truss_service_test TEST_PREFIX "truss." DISCOVERY_TIMEOUT 30
    PROPERTIES TIMEOUT 120)
endif()
