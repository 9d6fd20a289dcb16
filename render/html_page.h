// Internal to render/: the self-contained 3D page of render.h (kHtml).
//
// One HTML file with everything inlined: page.css, three.js and
// OrbitControls from Debian's libjs-three (embedded at build time, see
// render/CMakeLists.txt), the scene as JSON and page/page.js, which
// documents the page's contract (ready marker, boxes drawn, test hooks).
#pragma once

#include <string>
#include <vector>

#include "render/render.h"
#include "render/scene.h"

namespace palletplan::render {

std::string PalletsHtml(const std::vector<PalletScene>& pallets, const RenderOptions& options);
std::string TrussHtml(const TrussScene& truss, const RenderOptions& options);

// The version of the three.js build the page inlines ("111").
std::string ThreeJsRevision();

}  // namespace palletplan::render
