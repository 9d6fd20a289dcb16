// Checks on pictures, independent of the renderer: SVG parsed by libxml2
// (queried with XPath), PNG decoded by cairo.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "palletplan/v1/pallet.pb.h"

namespace palletplan::testing {

// A parsed SVG document. Parse() fails the calling test (ADD_FAILURE) and
// returns null when `svg` is not well-formed XML.
class SvgDoc {
 public:
  static std::unique_ptr<SvgDoc> Parse(const std::string& svg);
  ~SvgDoc();
  // Attribute maps of the elements matching `xpath` (SVG's namespace is
  // bound to the prefix "s": "//s:g[@class='box']").
  std::vector<std::map<std::string, std::string>> Select(const std::string& xpath) const;
  // The text content of the matching elements.
  std::vector<std::string> Texts(const std::string& xpath) const;

 private:
  SvgDoc() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Image {
  int width = 0, height = 0;
  std::vector<uint32_t> rgb;  // 0xRRGGBB per pixel, row by row
  bool ok() const { return width > 0 && height > 0; }
};
// Decodes PNG bytes; an empty Image when they are not a PNG.
Image DecodePng(const std::string& png);
// Pixels within `tolerance` (per channel) of 0xRRGGBB `colour`.
int CountColour(const Image& image, uint32_t colour, int tolerance = 3);
// Distinct colours in the image.
int DistinctColours(const Image& image);
// "#4e79a7" -> 0x4e79a7.
uint32_t ParseHex(const std::string& hex);

std::string ReadFileOrDie(const std::string& path);
v1::Plan ReadPlanOrDie(const std::string& path);
v1::PlanPalletRequest ReadOrderOrDie(const std::string& path);

}  // namespace palletplan::testing
