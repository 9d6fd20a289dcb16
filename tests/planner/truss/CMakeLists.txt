palletplan_test(truss_tests
  SOURCES
    truss_checker.cc
    truss_job_test.cc
    truss_stability_test.cc
    truss_placer_test.cc
    truss_saw_test.cc
  LINK palletplan::truss nlohmann_json::nlohmann_json
  DISCOVER TEST_PREFIX "truss." DISCOVERY_TIMEOUT 60)

palletplan_test(truss_replay_tests SOURCES truss_replay_test.cc
  LINK palletplan::physics palletplan::truss
  DISCOVER TEST_PREFIX "truss." DISCOVERY_TIMEOUT 60)
