find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the folders they test. Data files live in tests/data/.
set(PALLETPLAN_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# palletplan_test(<name> SOURCES <src>... LINK <dep>... [DISCOVER <gtest_discover_tests args>])
# A GoogleTest program with the test helpers (tests/**/*.h) and
# PALLETPLAN_TEST_DATA.
function(palletplan_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LINK;DISCOVER")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} palletplan::test_headers GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
  gtest_discover_tests(${name} ${ARG_DISCOVER})
endfunction()

foreach(dir planner physics app jobs api server render clients bench scripts)
  add_subdirectory(${dir})
endforeach()
