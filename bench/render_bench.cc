// render_bench: how long a plan takes to draw (render/render.h) and how
// long its 3D page takes to open in headless chromium.
//
//   render_bench PLAN.json [--order ORDER.json] [--boxes N] [--repeat R]
//                [--out DIR] [--no-browser]
//
// --boxes N draws the first N boxes in loading order (a load as it stands
// after N steps). Prints, per format, the median wall and CPU time of R
// renders and the bytes; then the page's open time: from Page.navigate to
// the page's ready marker (first frame drawn with every box), median of R
// loads in one browser, and its boxes drawn. docs/BENCHMARKS.md records it.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "api/plan_files.h"
#include "render/painter.h"
#include "render/proto/from_proto.h"
#include "render/render.h"
#include "render/testing/headless_chromium.h"

namespace palletplan {
namespace {

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace
}  // namespace palletplan

int main(int argc, char** argv) {
  using namespace palletplan;
  CLI::App app{"render_bench: time SVG / PNG / HTML pictures of a plan and the page's open time"};
  std::string plan_path, order_path, out_dir;
  int boxes = 0, repeat = 5;
  bool no_browser = false;
  app.add_option("plan", plan_path, "plan file (JSON)")->required();
  app.add_option("--order", order_path, "the plan's order (PlanPalletRequest)");
  app.add_option("--boxes", boxes, "draw the first N boxes in loading order (0 = all)");
  app.add_option("--repeat", repeat, "renders (and page loads) per figure")->capture_default_str();
  app.add_option("--out", out_dir, "keep the pictures in this folder");
  app.add_flag("--no-browser", no_browser, "skip the page's open time");
  CLI11_PARSE(app, argc, argv);

  v1::Plan plan;
  if (absl::StatusOr<std::string> read = ReadForeignPlanFile(plan_path, &plan); !read.ok()) {
    std::cerr << read.status() << "\n";
    return 3;
  }
  v1::PlanPalletRequest order;
  if (!order_path.empty()) {
    absl::StatusOr<v1::PlanPalletRequest> o = ReadPlanRequestFile(order_path);
    if (!o.ok()) {
      std::cerr << o.status() << "\n";
      return 3;
    }
    order = *o;
  }
  absl::StatusOr<render::PalletScene> scene =
      render::PalletSceneFromProto(plan, order_path.empty() ? nullptr : &order);
  if (!scene.ok()) {
    std::cerr << scene.status() << "\n";
    return 3;
  }
  if (boxes > 0 && boxes < static_cast<int>(scene->placements.size())) {
    scene->placements.resize(boxes);
    if (scene->replay && !scene->replay->boxes.empty()) scene->replay->boxes.resize(boxes);
  }
  std::printf("plan: %s, %zu boxes drawn\n", plan_path.c_str(), scene->placements.size());
  {
    std::vector<Box> boxes;
    for (const Placement& p : scene->placements) boxes.push_back(p.box);
    const double c0 = CpuSeconds();
    const render::IsoPainting painting = render::PaintIsometric(boxes);
    std::printf("painter: %d pieces from %zu boxes (cycles cut), %d unresolved, cpu %.3f s\n",
                painting.pieces, boxes.size(), painting.unresolved, CpuSeconds() - c0);
  }
  const std::string dir =
      out_dir.empty() ? std::filesystem::temp_directory_path().string() : out_dir;
  std::string html_path;
  for (const auto& [format, name] :
       {std::pair{render::Format::kSvg, "svg"}, std::pair{render::Format::kPng, "png"},
        std::pair{render::Format::kHtml, "html"}}) {
    std::vector<double> wall, cpu;
    std::string bytes;
    for (int r = 0; r < repeat; ++r) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = CpuSeconds();
      absl::StatusOr<std::string> out = render::RenderPallets({*scene}, format);
      cpu.push_back(CpuSeconds() - c0);
      wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      if (!out.ok()) {
        std::cerr << name << ": " << out.status() << "\n";
        return 1;
      }
      bytes = *std::move(out);
    }
    const std::string path =
        (std::filesystem::path(dir) / (std::string("render_bench.") + name)).string();
    if (absl::Status w = render::WritePictureFile(path, bytes); !w.ok()) {
      std::cerr << w << "\n";
      return 1;
    }
    if (format == render::Format::kHtml) html_path = path;
    std::printf("%-4s  wall %.3f s  cpu %.3f s  (median of %d)  %zu bytes  %s\n", name,
                Median(wall), Median(cpu), repeat, bytes.size(), path.c_str());
  }
  if (no_browser) return 0;

  absl::StatusOr<std::string> chromium = testing::HeadlessChromium::FindChromium();
  if (!chromium.ok()) {
    std::cerr << chromium.status() << "\n";
    return 1;
  }
  absl::StatusOr<std::unique_ptr<testing::HeadlessChromium>> browser =
      testing::HeadlessChromium::Start(*chromium, 1200, 800);
  if (!browser.ok()) {
    std::cerr << browser.status() << "\n";
    return 1;
  }
  std::vector<double> open, in_page;
  std::string drawn;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    if (absl::Status nav =
            (*browser)->Navigate("file://" + std::filesystem::absolute(html_path).string() +
                                 "?load=" + std::to_string(r));
        !nav.ok()) {
      std::cerr << nav << "\n";
      return 1;
    }
    absl::StatusOr<double> ready = (*browser)->WaitFor("document.body.dataset.ready === '1'", 120);
    if (!ready.ok()) {
      std::cerr << ready.status() << "\n";
      return 1;
    }
    open.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    absl::StatusOr<nlohmann::json> n = (*browser)->Evaluate("document.body.dataset.boxesDrawn");
    drawn = n.ok() ? n->get<std::string>() : "?";
    absl::StatusOr<nlohmann::json> ms = (*browser)->Evaluate("+document.body.dataset.readyMs");
    in_page.push_back(ms.ok() && ms->is_number() ? ms->get<double>() / 1000 : 0);
    std::printf("page  load %d: %.3f s (page's own clock: %.3f s from navigation start to ready)\n",
                r + 1, open.back(), in_page.back());
  }
  std::printf(
      "page  open %.3f s wall (navigate to ready marker, median of %d, max %.3f s; page's own "
      "clock "
      "median %.3f s), %s boxes drawn\n",
      Median(open), repeat, *std::max_element(open.begin(), open.end()), Median(in_page),
      drawn.c_str());
  return 0;
}
