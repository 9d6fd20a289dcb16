# Pictures of plans (render/render.h): SVG, PNG (librsvg + cairo) and a
# self-contained three.js page. Three targets, one folder each (docs/LAYOUT.md):
#   palletplan::render        the renderer; planner domain types in, bytes out
#   palletplan::render_proto  scenes from the API's messages (render/proto/;
#                             the enum conversions are api/'s)
#   palletplan::headless_chromium  drives Debian's chromium over the DevTools
#                             protocol, for the page's tests and benchmark
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)

# The page inlines three.js and OrbitControls from Debian's libjs-three.
set(PALLETPLAN_THREE_DIR /usr/share/javascript/three)
set(PALLETPLAN_THREE_JS ${PALLETPLAN_THREE_DIR}/three.min.js)
set(PALLETPLAN_ORBIT_CONTROLS_JS ${PALLETPLAN_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(f ${PALLETPLAN_THREE_JS} ${PALLETPLAN_ORBIT_CONTROLS_JS})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "render: ${f} is missing: install Debian's libjs-three (scripts/install-deps.sh)")
  endif()
endforeach()
set(PALLETPLAN_PAGE_JS ${CMAKE_CURRENT_SOURCE_DIR}/page/page.js)
set(PALLETPLAN_PAGE_CSS ${CMAKE_CURRENT_SOURCE_DIR}/page/page.css)

palletplan_library(palletplan_render DIR render
  SOURCES
    assets.cc
    colours.cc
    html_page.cc
    painter.cc
    pallet_svg.cc
    png.cc
    render.cc
    support.cc
    svg.cc
    truss_svg.cc
  PUBLIC palletplan::planner palletplan::truss absl::status absl::statusor
  PRIVATE PkgConfig::RSVG nlohmann_json::nlohmann_json)
set_source_files_properties(assets.cc PROPERTIES
  COMPILE_DEFINITIONS "PALLETPLAN_THREE_JS=\"${PALLETPLAN_THREE_JS}\";PALLETPLAN_ORBIT_CONTROLS_JS=\"${PALLETPLAN_ORBIT_CONTROLS_JS}\";PALLETPLAN_PAGE_JS=\"${PALLETPLAN_PAGE_JS}\";PALLETPLAN_PAGE_CSS=\"${PALLETPLAN_PAGE_CSS}\""
  OBJECT_DEPENDS "${PALLETPLAN_THREE_JS};${PALLETPLAN_ORBIT_CONTROLS_JS};${PALLETPLAN_PAGE_JS};${PALLETPLAN_PAGE_CSS}")

palletplan_library(palletplan_render_proto DIR render/proto
  SOURCES proto/from_proto.cc
  PUBLIC palletplan::render palletplan::proto absl::statusor
  PRIVATE palletplan::api absl::strings)

palletplan_library(palletplan_headless_chromium DIR render/testing
  SOURCES testing/headless_chromium.cc
  PUBLIC absl::status absl::statusor nlohmann_json::nlohmann_json
  PRIVATE absl::strings)
