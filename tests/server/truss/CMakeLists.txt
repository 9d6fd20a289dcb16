palletplan_test(truss_service_test SOURCES truss_service_test.cc
  LINK palletplan::server palletplan::truss
  DISCOVER TEST_PREFIX "truss." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
