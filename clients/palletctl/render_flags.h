// Pictures from palletctl: the `render` subcommand's options and the
// `--render OUT` flag of plan / verify / truss, over render/render.h.
// The output's extension picks the picture: .svg, .png or .html.
#pragma once

#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "clients/palletctl/common.h"
#include "palletplan/v1/pallet.pb.h"
#include "palletplan/v1/truss.pb.h"
#include "render/render.h"

namespace palletplan::palletctl {

struct RenderFlags {
  std::string path;  // the picture to write; "" = none
  std::string colour_by = "sku";
  bool seq_numbers = false;
  int layers = 8;

  // `names` ("--render" or "-o,--output") as the picture's path, checked
  // for a known extension at parse time.
  void AddPathTo(CLI::App* app, const std::string& names, const std::string& help);
  // --colour-by, --seq-numbers, --layers.
  void AddOptionsTo(CLI::App* app);
  render::RenderOptions Options() const;
};

// Draws `plans` (with their `order` when not null) to flags.path; nothing
// when the path is empty. Returns kOk, or the reported error's code:
// kInvalidInput for a plan that cannot be drawn (the message names the
// field), kError when the file cannot be made or written.
int WritePlanPicture(const GlobalOptions& global, const RenderFlags& flags,
                     const std::vector<v1::Plan>& plans, const v1::PlanPalletRequest* order);
int WriteTrussPicture(const GlobalOptions& global, const RenderFlags& flags,
                      const v1::TrussPlan& plan, const v1::PlanTrussRequest* job);

}  // namespace palletplan::palletctl
