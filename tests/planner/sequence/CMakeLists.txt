# Loading sequence (Pienkosz): the paper's examples, Theorems 1-4 as
# properties, an independent replay checker.
add_executable(sequence_test loading_sequence_test.cc)
target_link_libraries(sequence_test PRIVATE palletplan::sequence GTest::gtest_main)
gtest_discover_tests(sequence_test TEST_PREFIX "sequence.")
