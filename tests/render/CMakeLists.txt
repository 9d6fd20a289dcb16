# render/: the painter against ray casting, the SVG / PNG pictures parsed
# with libxml2 and cairo, and the 3D page in headless chromium.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RENDER_TEST REQUIRED IMPORTED_TARGET libxml-2.0 cairo)

add_executable(render_painter_test painter_test.cc)
target_link_libraries(render_painter_test PRIVATE palletplan::render GTest::gtest_main)
gtest_discover_tests(render_painter_test DISCOVERY_TIMEOUT 30)

if(TARGET palletplan::render_proto AND TARGET palletplan::convert)
  add_executable(render_picture_test picture_test.cc picture_checks.cc)
  target_link_libraries(render_picture_test PRIVATE palletplan::render_proto palletplan::convert
    PkgConfig::RENDER_TEST GTest::gtest_main)
  target_compile_definitions(render_picture_test PRIVATE
    PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}" PALLETPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(render_picture_test DISCOVERY_TIMEOUT 30)

  add_executable(render_page_test page_test.cc picture_checks.cc)
  target_link_libraries(render_page_test PRIVATE palletplan::render_proto palletplan::convert
    palletplan::headless_chromium PkgConfig::RENDER_TEST GTest::gtest_main)
  target_compile_definitions(render_page_test PRIVATE PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}")
  gtest_discover_tests(render_page_test DISCOVERY_TIMEOUT 30)
endif()

if(TARGET palletctl)
  add_executable(render_command_test render_command_test.cc picture_checks.cc
    ${PROJECT_SOURCE_DIR}/tests/clients/subprocess.cc)
  target_link_libraries(render_command_test PRIVATE palletplan::convert PkgConfig::RENDER_TEST
    GTest::gtest_main)
  target_compile_definitions(render_command_test PRIVATE
    PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}" PALLETPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PALLETCTL_PATH="$<TARGET_FILE:palletctl>")
  add_dependencies(render_command_test palletctl)
  gtest_discover_tests(render_command_test DISCOVERY_TIMEOUT 30)
endif()
