#include "ink_map.hpp"

#include "figure_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace switchyard::render::detail {

InkMap::InkMap(int width, int height, double x0, double y0, const std::vector<double>& coverage)
    : w_(width), h_(height), x0_(x0), y0_(y0),
      sum_(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1), 0.0) {
  const auto W = static_cast<std::size_t>(w_ + 1);
  for (int j = 0; j < h_; ++j) {
    double row = 0.0;
    for (int i = 0; i < w_; ++i) {
      row += coverage[static_cast<std::size_t>(j) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(i)];
      sum_[static_cast<std::size_t>(j + 1) * W + static_cast<std::size_t>(i + 1)] =
          sum_[static_cast<std::size_t>(j) * W + static_cast<std::size_t>(i + 1)] + row;
    }
  }
}

double InkMap::ink(const Rect& r) const {
  if (w_ == 0 || h_ == 0) return 0.0;
  const auto clampi = [](double v, int hi) { return std::clamp(static_cast<int>(std::floor(v)), 0, hi); };
  const int i0 = clampi(r.x - x0_, w_), i1 = clampi(std::ceil(r.right() - x0_), w_);
  const int j0 = clampi(r.y - y0_, h_), j1 = clampi(std::ceil(r.bottom() - y0_), h_);
  if (i1 <= i0 || j1 <= j0) return 0.0;
  const auto W = static_cast<std::size_t>(w_ + 1);
  const auto at = [&](int i, int j) { return sum_[static_cast<std::size_t>(j) * W + static_cast<std::size_t>(i)]; };
  return at(i1, j1) - at(i0, j1) - at(i1, j0) + at(i0, j0);
}

InkMap ink_map(const Figure& fig, const Axes& ax, const PanelGeom& g) {
  const int w = std::max(1, static_cast<int>(std::ceil(g.aw)));
  const int h = std::max(1, static_cast<int>(std::ceil(g.ah)));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_A8, w, h);
  cairo_t* cr = cairo_create(s);
  cairo_translate(cr, -g.ax, -g.ay);
  cairo_rectangle(cr, g.ax, g.ay, g.aw, g.ah);
  cairo_clip(cr);
  paint_items(cr, fig, ax, g);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::vector<double> coverage(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      coverage[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)] =
          data[static_cast<std::ptrdiff_t>(j) * stride + i] / 255.0;
  cairo_surface_destroy(s);
  return InkMap(w, h, g.ax, g.ay, coverage);
}

}  // namespace switchyard::render::detail
