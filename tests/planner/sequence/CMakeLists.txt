palletplan_test(sequence_test SOURCES loading_sequence_test.cc LINK palletplan::sequence
  DISCOVER TEST_PREFIX "sequence.")
