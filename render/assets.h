// Internal to render/: files embedded into the library at build time
// (render/CMakeLists.txt names them; assets.cc includes them with .incbin).
#pragma once

#include <string_view>

namespace palletplan::render::assets {

std::string_view ThreeJs();          // /usr/share/javascript/three/three.min.js
std::string_view OrbitControlsJs();  // .../examples/js/controls/OrbitControls.js
std::string_view PageJs();           // render/page/page.js
std::string_view PageCss();          // render/page/page.css

}  // namespace palletplan::render::assets
