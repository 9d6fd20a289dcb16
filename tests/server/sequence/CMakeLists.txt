palletplan_test(sequence_service_test SOURCES sequence_service_test.cc LINK palletplan::server
  DISCOVER TEST_PREFIX "sequence_service." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
