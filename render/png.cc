#include "render/png.h"

#include <cairo.h>
#include <librsvg/rsvg.h>

#include <cmath>
#include <memory>

namespace palletplan::render {
namespace {

struct CairoSurfaceFree {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct CairoFree {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
struct GObjectFree {
  void operator()(RsvgHandle* h) const { g_object_unref(h); }
};

absl::Status GError_(const char* what, GError* error) {
  const std::string message = std::string(what) + ": " + (error ? error->message : "unknown error");
  if (error) g_error_free(error);
  return absl::InternalError(message);
}

cairo_status_t Append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

absl::StatusOr<std::string> SvgToPng(const std::string& svg) {
  GError* error = nullptr;
  std::unique_ptr<RsvgHandle, GObjectFree> handle(
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error));
  if (!handle) return GError_("librsvg cannot read the SVG", error);
  gdouble width = 0, height = 0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(handle.get(), &width, &height)) {
    return absl::InternalError("librsvg: the SVG has no size in px");
  }
  const int w = static_cast<int>(std::ceil(width)), h = static_cast<int>(std::ceil(height));
  if (w <= 0 || h <= 0 || w > 32767 || h > 32767) {
    return absl::InvalidArgumentError("picture of " + std::to_string(w) + " x " +
                                      std::to_string(h) +
                                      " px: PNG is limited to 32767 px a side; write .svg");
  }
  std::unique_ptr<cairo_surface_t, CairoSurfaceFree> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(std::string("cairo: ") +
                               cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  std::unique_ptr<cairo_t, CairoFree> cr(cairo_create(surface.get()));
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  const RsvgRectangle viewport{0, 0, width, height};
  if (!rsvg_handle_render_document(handle.get(), cr.get(), &viewport, &error)) {
    return GError_("librsvg cannot draw the SVG", error);
  }
  cairo_surface_flush(surface.get());
  std::string png;
  const cairo_status_t written = cairo_surface_write_to_png_stream(surface.get(), Append, &png);
  if (written != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(std::string("cairo cannot write the PNG: ") +
                               cairo_status_to_string(written));
  }
  return png;
}

}  // namespace palletplan::render
