# Planner tests: components, properties on random orders (fixed seeds), and a
# quality test against a committed baseline.
add_executable(planner_test
  order_test.cc
  feature_maps_test.cc
  local_search_test.cc
  beam_search_test.cc
  planner_property_test.cc
  plan_checker_test.cc
  quality_test.cc
  test_orders.cc
  top_surface_test.cc
  layer_patterns_test.cc
  statics_test.cc
  robot_access_test.cc
  lookahead_test.cc
  order_planner_test.cc
)
target_link_libraries(planner_test PRIVATE palletplan::planner palletplan::sequence palletplan::convert
  GTest::gtest_main)
target_compile_definitions(planner_test PRIVATE
  PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
gtest_discover_tests(planner_test DISCOVERY_TIMEOUT 60)

foreach(dir truss sequence)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
