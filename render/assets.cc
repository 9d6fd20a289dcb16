// The embedded files of assets.h. Each is included verbatim by the
// assembler's .incbin (GCC / GNU as), between a start and an end symbol;
// the paths come from compile definitions set in render/CMakeLists.txt,
// which also makes this file rebuild when one of them changes.
#include "render/assets.h"

#define PALLETPLAN_INCBIN(name, path)   \
  __asm__(                              \
      ".section .rodata\n"              \
      ".global " #name                  \
      "_start\n"                        \
      ".global " #name                  \
      "_end\n"                          \
      ".balign 16\n" #name              \
      "_start:\n"                       \
      ".incbin \"" path "\"\n" #name    \
      "_end:\n"                         \
      ".byte 0\n"                       \
      ".previous\n");                   \
  extern "C" const char name##_start[]; \
  extern "C" const char name##_end[];

PALLETPLAN_INCBIN(palletplan_render_three_js, PALLETPLAN_THREE_JS)
PALLETPLAN_INCBIN(palletplan_render_orbit_controls_js, PALLETPLAN_ORBIT_CONTROLS_JS)
PALLETPLAN_INCBIN(palletplan_render_page_js, PALLETPLAN_PAGE_JS)
PALLETPLAN_INCBIN(palletplan_render_page_css, PALLETPLAN_PAGE_CSS)

namespace palletplan::render::assets {
namespace {
std::string_view Between(const char* start, const char* end) {
  return std::string_view(start, static_cast<size_t>(end - start));
}
}  // namespace

std::string_view ThreeJs() {
  return Between(palletplan_render_three_js_start, palletplan_render_three_js_end);
}
std::string_view OrbitControlsJs() {
  return Between(palletplan_render_orbit_controls_js_start,
                 palletplan_render_orbit_controls_js_end);
}
std::string_view PageJs() {
  return Between(palletplan_render_page_js_start, palletplan_render_page_js_end);
}
std::string_view PageCss() {
  return Between(palletplan_render_page_css_start, palletplan_render_page_css_end);
}

}  // namespace palletplan::render::assets
