palletplan_test(bench_csv_test SOURCES csv_test.cc LINK palletplan::bench_lib
  DISCOVER DISCOVERY_TIMEOUT 60)
