#include "tests/render/picture_checks.h"

#include <cairo.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "api/plan_files.h"
#include "gtest/gtest.h"

namespace palletplan::testing {

struct SvgDoc::Impl {
  xmlDocPtr doc = nullptr;
  ~Impl() {
    if (doc) xmlFreeDoc(doc);
  }
  template <typename F>
  void ForEach(const std::string& xpath, F f) const {
    xmlXPathContextPtr ctx = xmlXPathNewContext(doc);
    xmlXPathRegisterNs(ctx, BAD_CAST "s", BAD_CAST "http://www.w3.org/2000/svg");
    xmlXPathObjectPtr result = xmlXPathEvalExpression(BAD_CAST xpath.c_str(), ctx);
    if (result == nullptr) {
      ADD_FAILURE() << "bad XPath " << xpath;
    } else {
      if (result->nodesetval) {
        for (int i = 0; i < result->nodesetval->nodeNr; ++i) f(result->nodesetval->nodeTab[i]);
      }
      xmlXPathFreeObject(result);
    }
    xmlXPathFreeContext(ctx);
  }
};

std::unique_ptr<SvgDoc> SvgDoc::Parse(const std::string& svg) {
  std::unique_ptr<SvgDoc> d(new SvgDoc());
  d->impl_ = std::make_unique<Impl>();
  d->impl_->doc =
      xmlReadMemory(svg.data(), static_cast<int>(svg.size()), "picture.svg", nullptr,
                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE);
  if (d->impl_->doc == nullptr) {
    const xmlError* e = xmlGetLastError();
    ADD_FAILURE() << "not well-formed XML: " << (e && e->message ? e->message : "?");
    return nullptr;
  }
  return d;
}

SvgDoc::~SvgDoc() = default;

std::vector<std::map<std::string, std::string>> SvgDoc::Select(const std::string& xpath) const {
  std::vector<std::map<std::string, std::string>> out;
  impl_->ForEach(xpath, [&](xmlNodePtr node) {
    std::map<std::string, std::string> attrs;
    for (xmlAttrPtr a = node->properties; a != nullptr; a = a->next) {
      xmlChar* v = xmlNodeListGetString(node->doc, a->children, 1);
      attrs[reinterpret_cast<const char*>(a->name)] = v ? reinterpret_cast<const char*>(v) : "";
      xmlFree(v);
    }
    out.push_back(std::move(attrs));
  });
  return out;
}

std::vector<std::string> SvgDoc::Texts(const std::string& xpath) const {
  std::vector<std::string> out;
  impl_->ForEach(xpath, [&](xmlNodePtr node) {
    xmlChar* v = xmlNodeGetContent(node);
    out.push_back(v ? reinterpret_cast<const char*>(v) : "");
    xmlFree(v);
  });
  return out;
}

namespace {
struct PngReader {
  const std::string* data;
  size_t at = 0;
};
cairo_status_t ReadChunk(void* closure, unsigned char* out, unsigned int length) {
  auto* r = static_cast<PngReader*>(closure);
  if (r->at + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(out, r->data->data() + r->at, length);
  r->at += length;
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

Image DecodePng(const std::string& png) {
  PngReader reader{&png};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(ReadChunk, &reader);
  Image image;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    image.width = cairo_image_surface_get_width(s);
    image.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    image.rgb.resize(static_cast<size_t>(image.width) * image.height);
    for (int y = 0; y < image.height; ++y) {
      const uint32_t* row =
          reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
      for (int x = 0; x < image.width; ++x)
        image.rgb[static_cast<size_t>(y) * image.width + x] = row[x] & 0xffffff;
    }
  }
  cairo_surface_destroy(s);
  return image;
}

int CountColour(const Image& image, uint32_t colour, int tolerance) {
  int n = 0;
  for (uint32_t p : image.rgb) {
    bool near = true;
    for (int shift : {16, 8, 0}) {
      near &= std::abs(static_cast<int>((p >> shift) & 0xff) -
                       static_cast<int>((colour >> shift) & 0xff)) <= tolerance;
    }
    n += near;
  }
  return n;
}

int DistinctColours(const Image& image) {
  return static_cast<int>(std::set<uint32_t>(image.rgb.begin(), image.rgb.end()).size());
}

uint32_t ParseHex(const std::string& hex) {
  return static_cast<uint32_t>(std::strtoul(hex.c_str() + (hex[0] == '#'), nullptr, 16));
}

std::string ReadFileOrDie(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

v1::Plan ReadPlanOrDie(const std::string& path) {
  v1::Plan plan;
  const absl::StatusOr<std::string> read = ReadForeignPlanFile(path, &plan);
  EXPECT_TRUE(read.ok()) << read.status();
  return plan;
}

v1::PlanPalletRequest ReadOrderOrDie(const std::string& path) {
  const absl::StatusOr<v1::PlanPalletRequest> order = ReadPlanRequestFile(path);
  EXPECT_TRUE(order.ok()) << order.status();
  return order.ok() ? *order : v1::PlanPalletRequest();
}

}  // namespace palletplan::testing
