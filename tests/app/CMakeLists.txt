# The use cases and the pipeline's replay safety net (no gRPC).
palletplan_test(app_test
  SOURCES pipeline_test.cc plan_order_test.cc ${PROJECT_SOURCE_DIR}/tests/planner/test_orders.cc
  LINK palletplan::app palletplan::api absl::synchronization
  DISCOVER DISCOVERY_TIMEOUT 60)
