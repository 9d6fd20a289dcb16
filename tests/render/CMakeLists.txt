# render/: the painter against ray casting, the SVG / PNG pictures parsed
# with libxml2 and cairo, and the 3D page in headless chromium.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RENDER_TEST REQUIRED IMPORTED_TARGET libxml-2.0 cairo)

palletplan_test(render_painter_test SOURCES painter_test.cc LINK palletplan::render
  DISCOVER DISCOVERY_TIMEOUT 30)

palletplan_test(render_picture_test SOURCES picture_test.cc picture_checks.cc
  LINK palletplan::render_proto palletplan::api nlohmann_json::nlohmann_json
    PkgConfig::RENDER_TEST
  DISCOVER DISCOVERY_TIMEOUT 30)

palletplan_test(render_page_test SOURCES page_test.cc picture_checks.cc
  LINK palletplan::render_proto palletplan::api palletplan::headless_chromium
    PkgConfig::RENDER_TEST
  DISCOVER DISCOVERY_TIMEOUT 30)

# palletctl render against the committed docs/pictures, byte for byte.
palletplan_test(render_command_test
  SOURCES render_command_test.cc picture_checks.cc ${PROJECT_SOURCE_DIR}/tests/clients/subprocess.cc
  LINK palletplan::api PkgConfig::RENDER_TEST
  DISCOVER DISCOVERY_TIMEOUT 30)
target_compile_definitions(render_command_test PRIVATE
  PALLETPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PALLETCTL_PATH="$<TARGET_FILE:palletctl>")
add_dependencies(render_command_test palletctl)
