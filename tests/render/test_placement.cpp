// Legends and text labels placed off the data and off each other, checked on the pixels of the
// rendered figure (not on the placement code's own rectangles).
#include "render_test_util.hpp"

#include <cmath>
#include <limits>

using namespace rt;
using Eigen::Vector2d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDpi = 144.0;

r::Style area(r::Color fill, std::string label) {
  r::Style s;
  s.fill = fill;
  s.line.a = 0.0;
  s.label = std::move(label);
  return s;
}

r::Figure panel_with(double w, double h) {
  r::Figure f = r::make_figure(1, 1, w, h);
  f.at(0, 0).xlim = r::Range{0, 10};
  f.at(0, 0).ylim = r::Range{0, 10};
  return f;
}

int dark_pixels(const r::Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y).r < 0.5 && img.at(x, y).g < 0.5 && img.at(x, y).b < 0.5) ++n;
  return n;
}

}  // namespace

TEST_CASE("a legend with a free corner covers no pixel of the data") {
  // A disc in the lower right leaves the upper left free: the legend goes there and every
  // pixel of the plot area that the data coloured is the same with and without the legend.
  r::Figure with = panel_with(240, 200);
  r::draw_ball(with.at(0, 0), Vector2d(7, 3), 2.5, area(r::Color{1, 0, 0, 1}, "S_1"));
  r::Figure without = with;
  std::get<r::EllipseItem>(without.at(0, 0).items[0]).style.label.clear();
  const r::PanelView v = r::panel_view(with, 0);
  const r::PanelView v0 = r::panel_view(without, 0);
  REQUIRE(v.area_w == v0.area_w);  // the legend stayed inside: the layout did not change
  REQUIRE(v.area_h == v0.area_h);
  const r::Image a = r::rasterize(with, kDpi), b = r::rasterize(without, kDpi);
  const double s = kDpi / 72.0;
  int data_changed = 0, legend_pixels = 0;
  for (int y = static_cast<int>(v.area_y * s) + 2; y < static_cast<int>((v.area_y + v.area_h) * s) - 2; ++y)
    for (int x = static_cast<int>(v.area_x * s) + 2; x < static_cast<int>((v.area_x + v.area_w) * s) - 2; ++x) {
      const bool data = !near(b.at(x, y), r::white, 0.02) && !near(b.at(x, y), r::Color{0.86, 0.86, 0.86, 1}, 0.02);
      if (!near(a.at(x, y), b.at(x, y), 0.02)) (data ? ++data_changed : ++legend_pixels);
    }
  CHECK(data_changed == 0);
  CHECK(legend_pixels > 100);  // the legend was drawn, inside the plot area
}

TEST_CASE("a legend with no free spot inside goes outside the plot area, and the panel stays aligned") {
  // A box over the whole view: any place inside would cover data.
  for (const auto& [w, h] : {std::pair{420.0, 200.0}, std::pair{200.0, 300.0}}) {
    CAPTURE(w);
    r::Figure f = panel_with(w, h);
    r::draw_box(f.at(0, 0), Vector2d(-kInf, -kInf), Vector2d(kInf, kInf), area(r::Color{0, 0, 1, 1}, "everything"));
    r::Figure bare = f;
    std::get<r::BoxItem>(bare.at(0, 0).items[0]).style.label.clear();
    const r::PanelView v = r::panel_view(f, 0), v0 = r::panel_view(bare, 0);
    CHECK((v.area_w < v0.area_w || v.area_h < v0.area_h));  // room was made outside
    const r::Image img = r::rasterize(f, kDpi);
    const double s = kDpi / 72.0;
    int not_blue = 0;  // inside the plot area nothing but the box (and grid-free) colour
    for (int y = static_cast<int>(v.area_y * s) + 2; y < static_cast<int>((v.area_y + v.area_h) * s) - 2; ++y)
      for (int x = static_cast<int>(v.area_x * s) + 2; x < static_cast<int>((v.area_x + v.area_w) * s) - 2; ++x)
        if (!near(img.at(x, y), r::Color{0, 0, 1, 1}, 0.02)) ++not_blue;
    CHECK(not_blue == 0);
    // and the legend's text is drawn somewhere (outside the area)
    CHECK(dark_pixels(img) > dark_pixels(r::rasterize(bare, kDpi)) + 50);
  }
  // Panels of one column share their left edge, whatever their tick labels' widths.
  r::Figure f = r::make_figure(2, 1, 300, 300);
  f.at(0, 0).ylim = r::Range{0, 1};
  f.at(1, 0).ylim = r::Range{-12345, 12345};
  for (int k = 0; k < 2; ++k) {
    f.at(k, 0).xlim = r::Range{0, 10};
    r::plot_curve(f.at(k, 0), std::vector<double>{0, 10}, std::vector<double>{0, 0}, r::series_style(0));
  }
  CHECK(r::panel_view(f, 0).area_x == r::panel_view(f, 1).area_x);
  CHECK(r::panel_view(f, 0).area_w == r::panel_view(f, 1).area_w);
}

TEST_CASE("texts asked for at one place are drawn apart, inside the plot area") {
  const auto figure_with = [](int copies) {
    r::Figure f = panel_with(240, 200);
    for (int k = 0; k < copies; ++k) r::text(f.at(0, 0), Vector2d(5, 5), "12.5 s", r::Anchor::Bottom, 9.0);
    return f;
  };
  const int frame = dark_pixels(r::rasterize(figure_with(0), kDpi));  // frame, ticks, tick labels
  const int one = dark_pixels(r::rasterize(figure_with(1), kDpi)) - frame;
  REQUIRE(one > 30);
  for (int copies : {2, 3, 6}) {
    CAPTURE(copies);
    // Overlapping copies would darken about as many pixels as one; apart, each adds its own
    // (leader lines add a little more).
    const int n = dark_pixels(r::rasterize(figure_with(copies), kDpi)) - frame;
    CHECK(n >= static_cast<int>(0.95 * copies * one));
  }
  // A text that overlaps no other keeps the place its author asked for: the same pixels.
  r::Figure alone = figure_with(1);
  r::Figure two = alone;
  r::text(two.at(0, 0), Vector2d(1, 9), "far away", r::Anchor::Center, 9.0);
  r::Figure far_only = panel_with(240, 200);
  r::text(far_only.at(0, 0), Vector2d(1, 9), "far away", r::Anchor::Center, 9.0);
  const r::Image a = r::rasterize(two, kDpi), b = r::rasterize(alone, kDpi), c = r::rasterize(far_only, kDpi);
  int moved = 0;  // every dark pixel of the two-text figure is one of the single-text figures'
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (a.at(x, y).r < 0.5 && b.at(x, y).r >= 0.5 && c.at(x, y).r >= 0.5) ++moved;
  CHECK(moved == 0);
}
