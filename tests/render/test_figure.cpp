// 2-D figures: ticks, styles, text, and drawn sets landing on the right pixels.
#include "render_test_util.hpp"

#include <switchyard/sets.hpp>

#include <limits>

using namespace rt;
using Eigen::Vector2d;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const r::Color kRed{1, 0, 0, 1};

r::Figure one_panel(double w = 200, double h = 200) {
  r::Figure f = r::make_figure(1, 1, w, h);
  f.at(0, 0).xlim = r::Range{0, 10};
  f.at(0, 0).ylim = r::Range{0, 10};
  return f;
}
r::Style solid(r::Color c) {
  r::Style s;
  s.fill = c;
  s.line.a = 0.0;
  return s;
}
}  // namespace

TEST_CASE("ticks fall on round numbers and automatic limits widen to them") {
  CHECK(r::ticks(r::Range{0, 10}) == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(r::ticks(r::Range{-6, 6}) == std::vector<double>{-6, -4, -2, 0, 2, 4, 6});
  const auto t = r::ticks(r::Range{0.13, 0.87});
  REQUIRE(t.size() >= 3);
  for (double v : t) CHECK(std::abs(v * 10 - std::round(v * 10)) < 1e-9);
  CHECK(r::ticks(r::Range{-4, 4}, 2).size() >= 2);  // never fewer than two ticks
  const r::Range nr = r::nice_range(0.3, 9.7);
  CHECK(nr.lo == 0.0);
  CHECK(nr.hi == 10.0);
  CHECK_THROWS_AS(r::nice_range(1.0, 0.0), std::invalid_argument);
}

TEST_CASE("palette and styles stay apart in greyscale") {
  for (int i = 0; i < r::palette_size(); ++i) {
    const double a = r::lightness(r::palette(i)), b = r::lightness(r::palette(i + 1));
    CHECK_MESSAGE(std::abs(a - b) >= 12.0, "palette ", i, " and ", i + 1, " lightness ", a, " vs ", b);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      CHECK(r::series_style(i).dash != r::series_style(j).dash);
      CHECK(r::series_style(i).marker != r::series_style(j).marker);
    }
  CHECK(r::lightness(r::white) == doctest::Approx(100.0).epsilon(1e-6));
  CHECK(r::lightness(r::black) == doctest::Approx(0.0));
  CHECK(r::parse_color("#ff8000") == r::rgb(0xff8000));
  CHECK_THROWS_AS(r::parse_color("red"), std::invalid_argument);
}

TEST_CASE("text markup: scripts are smaller and stacked, accents add height") {
  const double fs = 10;
  const auto p = r::measure_text("p", fs), px = r::measure_text("px", fs), p_x = r::measure_text("p_x", fs);
  CHECK(p_x.width > p.width);
  CHECK(p_x.width < px.width);       // the subscript is smaller than the base size
  CHECK(p_x.descent > p.descent);    // and lowered
  const auto q = r::measure_text("q", fs), q12 = r::measure_text("q_1^{12}", fs), q_1 = r::measure_text("q_1", fs);
  const auto q_12 = r::measure_text("q^{12}", fs);
  CHECK(q12.width == doctest::Approx(std::max(q_1.width, q_12.width)).epsilon(1e-9));  // stacked
  CHECK(q12.width > q.width);
  CHECK(q12.ascent > q.ascent);
  CHECK(r::measure_text("\\dot{p}", fs).ascent > p.ascent);
  CHECK(r::measure_text("\\dot{p}", fs).width == doctest::Approx(p.width));
  CHECK(r::plain_text("\\alpha_1 \\in \\mathbb{R}") == "α1 ∈ℝ");  // text spaces are kept, a command eats one
  CHECK(r::plain_text("q_1^{12}") == "q112");
  CHECK(r::plain_text("a\\_b\\{c\\}") == "a_b{c}");
  CHECK(r::plain_text("\\unknown") == "\\unknown");
}

TEST_CASE("a filled box lands on the pixels its limits say") {
  r::Figure f = one_panel();
  r::fill_polygon(f.at(0, 0), {{2, 6}, {4, 6}, {4, 8}, {2, 8}}, solid(kRed));
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(v.xlim == r::Range{0, 10});
  CHECK(v.ylim == r::Range{0, 10});
  CHECK(v.area_x > 0);
  CHECK(v.area_y > 0);
  CHECK(v.area_x + v.area_w < f.width);
  CHECK(v.area_y + v.area_h < f.height);
  CHECK(v.area_w > 0.6 * f.width);
  for (double dpi : {72.0, 144.0}) {
    const r::Image img = r::rasterize(f, dpi);
    CHECK(img.width == static_cast<int>(std::lround(200 * dpi / 72)));
    CHECK_MESSAGE(near(pixel_at(img, v, 3, 7, dpi), kRed), str(pixel_at(img, v, 3, 7, dpi)));
    for (auto [x, y] : {std::pair{1.5, 7.0}, {4.5, 7.0}, {3.0, 5.5}, {3.0, 8.5}})
      CHECK(near(pixel_at(img, v, x, y, dpi), r::white));
    // the red run along the row through y = 7 starts and ends where x = 2 and x = 4 map to
    const double s = dpi / 72.0;
    const int row = static_cast<int>((v.area_y + (10 - 7) / 10.0 * v.area_h) * s);
    int first = -1, last = -1;
    for (int x = 0; x < img.width; ++x)
      if (near(img.at(x, row), kRed, 0.3)) {
        if (first < 0) first = x;
        last = x;
      }
    CHECK(std::abs(first - (v.area_x + 0.2 * v.area_w) * s) <= 1.0);
    CHECK(std::abs(last + 1 - (v.area_x + 0.4 * v.area_w) * s) <= 1.0);
  }
}

TEST_CASE("translucent fills composite: colour at known points") {
  r::Figure f = one_panel();
  r::fill_polygon(f.at(0, 0), {{1, 1}, {6, 1}, {6, 6}, {1, 6}}, solid(r::Color{0, 0, 1, 0.5}));
  r::fill_polygon(f.at(0, 0), {{4, 4}, {9, 4}, {9, 9}, {4, 9}}, solid(r::Color{1, 0, 0, 0.5}));
  const r::Image img = r::rasterize(f, 72);
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(near(pixel_at(img, v, 2, 2), r::Color{0.5, 0.5, 1.0, 1}));
  CHECK(near(pixel_at(img, v, 8, 8), r::Color{1.0, 0.5, 0.5, 1}));
  // red over (blue over white): r = 0.5 + 0.5 * 0.5, g = 0.5 * 0.5, b = 0.5 * 1
  CHECK_MESSAGE(near(pixel_at(img, v, 5, 5), r::Color{0.75, 0.25, 0.5, 1}), str(pixel_at(img, v, 5, 5)));
  CHECK(near(pixel_at(img, v, 8, 2), r::white));
}

TEST_CASE("a ball is a disc: inside and outside points near its rim") {
  r::Figure f = one_panel();
  r::draw_ball(f.at(0, 0), Vector2d(5, 5), 2.0, solid(kRed));
  const r::Image img = r::rasterize(f, 144);
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(near(pixel_at(img, v, 6.8, 5, 144), kRed));
  CHECK(near(pixel_at(img, v, 7.2, 5, 144), r::white));
  CHECK(near(pixel_at(img, v, 6.3, 6.3, 144), kRed));    // distance 1.84
  CHECK(near(pixel_at(img, v, 6.55, 6.55, 144), r::white));  // distance 2.19: outside the disc, inside its box
}

TEST_CASE("a box unbounded in x is clipped to the view and marked with arrows") {
  r::Figure f = one_panel();
  r::Style st = solid(r::Color{0, 0, 1, 0.3});
  st.line = r::black;
  st.line_width = 1.5;
  st.label = "S";
  r::draw_box(f.at(0, 0), Vector2d(-kInf, 2), Vector2d(kInf, 5), st);
  const r::Image img = r::rasterize(f, 144);
  const r::PanelView v = r::panel_view(f, 0);
  const r::Color fill{0.7, 0.7, 1.0, 1};
  CHECK(near(pixel_at(img, v, 0.5, 4.5, 144), fill));
  CHECK(near(pixel_at(img, v, 9.7, 2.5, 144), fill));
  CHECK(near(pixel_at(img, v, 5, 1, 144), r::white));
  // the outward arrow on the right side: dark pixels just inside the right edge at mid height
  const double s = 2.0;
  const int row = static_cast<int>((v.area_y + (10 - 3.5) / 10.0 * v.area_h) * s);
  const int col = static_cast<int>((v.area_x + v.area_w - 6.0) * s);
  int dark = 0;
  for (int dy = -2; dy <= 2; ++dy)
    if (img.at(col, row + dy).r < 0.3) ++dark;
  CHECK(dark >= 1);
  // the finite sides are outlined (dark at y = 5), the open sides are not
  CHECK(pixel_at(img, v, 5, 5.0, 144).r < 0.4);
  // automatic limits ignore the infinite bounds
  r::Figure g = r::make_figure(1, 1, 200, 200);
  r::draw_box(g.at(0, 0), Vector2d(-kInf, 2), Vector2d(kInf, 5), st);
  r::fill_polygon(g.at(0, 0), {{-1, 0}, {3, 0}, {3, 1}}, solid(kRed));
  const r::PanelView gv = r::panel_view(g, 0);
  CHECK(gv.xlim.lo >= -2.0);
  CHECK(gv.xlim.hi <= 4.0);
  CHECK(gv.ylim.hi >= 5.0);
  CHECK_THROWS_AS(r::draw_box(g.at(0, 0), Vector2d(3, 0), Vector2d(1, 1), st), std::invalid_argument);
}

TEST_CASE("sets of the sets module are drawn exactly from their projections") {
  r::Figure f = one_panel();
  // parallelogram c +- g1 +- g2 with g1 = (2, 0), g2 = (1, 1): vertices (2,4) (6,4) (8,6) (4,6)
  Eigen::MatrixXd G(3, 2);
  G << 2, 1, 7, 7, 0, 1;  // row 1 is not plotted
  const switchyard::Zonotope z(Eigen::Vector3d(5, 0, 5), G);
  r::draw_set(f.at(0, 0), z, solid(kRed), {0, 2});
  const r::Image img = r::rasterize(f, 144);
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(near(pixel_at(img, v, 5, 5, 144), kRed));
  CHECK(near(pixel_at(img, v, 6.0, 4.5, 144), kRed));
  CHECK(near(pixel_at(img, v, 7.5, 4.3, 144), r::white));  // in the bounding box, outside the polygon
  CHECK(near(pixel_at(img, v, 2.5, 5.8, 144), r::white));

  r::Figure h = one_panel();
  const switchyard::Box b(Eigen::Vector2d(1, -kInf), Eigen::Vector2d(3, kInf));
  r::draw_set(h.at(0, 0), b, solid(kRed));
  const switchyard::Ball ball(Eigen::Vector3d(0, 7, 7), 1.0);
  r::draw_set(h.at(0, 0), ball, solid(r::Color{0, 0, 1, 1}), {1, 2});
  const r::Image hi = r::rasterize(h, 144);
  const r::PanelView hv = r::panel_view(h, 0);
  CHECK(near(pixel_at(hi, hv, 2, 0.2, 144), kRed));
  CHECK(near(pixel_at(hi, hv, 2, 9.8, 144), kRed));
  CHECK(near(pixel_at(hi, hv, 7, 7, 144), r::Color{0, 0, 1, 1}));
  CHECK(near(pixel_at(hi, hv, 7.8, 7.8, 144), r::white));
  CHECK_THROWS_AS(r::draw_set(h.at(0, 0), z, solid(kRed), {0, 3}), std::invalid_argument);
}

TEST_CASE("curves, markers, arrows and text put ink where expected") {
  r::Figure f = one_panel();
  r::Style s = r::series_style(0);
  s.line = r::black;
  s.dash = r::Dash::Solid;
  s.line_width = 2.0;
  r::plot_curve(f.at(0, 0), std::vector<double>{1, 9}, std::vector<double>{2, 2}, s);
  r::text(f.at(0, 0), Vector2d(5, 8), "p_x");
  const r::Image img = r::rasterize(f, 144);
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(pixel_at(img, v, 5, 2, 144).r < 0.2);   // on the line
  CHECK(near(pixel_at(img, v, 5, 3, 144), r::white));
  int ink = 0;  // the text around (5, 8)
  for (double dx = -0.6; dx <= 0.6; dx += 0.05)
    for (double dy = -0.4; dy <= 0.4; dy += 0.05)
      if (pixel_at(img, v, 5 + dx, 8 + dy, 144).r < 0.5) ++ink;
  CHECK(ink > 5);
  CHECK_THROWS_AS(r::plot_curve(f.at(0, 0), std::vector<double>{1}, std::vector<double>{1, 2}, s), std::invalid_argument);
  CHECK_THROWS_AS(r::fill_polygon(f.at(0, 0), {{0, 0}, {1, 1}}, s), std::invalid_argument);
  CHECK_THROWS_AS(r::make_figure(0, 1), std::invalid_argument);
  CHECK_THROWS_AS(f.at(1, 0), std::out_of_range);
}

TEST_CASE("equal aspect: one data unit has the same length on both axes") {
  r::Figure f = r::make_figure(1, 1, 300, 150);
  f.at(0, 0).equal_aspect = true;
  f.at(0, 0).xlim = r::Range{0, 1};
  f.at(0, 0).ylim = r::Range{0, 1};
  const r::PanelView v = r::panel_view(f, 0);
  CHECK(v.area_w / (v.xlim.hi - v.xlim.lo) == doctest::Approx(v.area_h / (v.ylim.hi - v.ylim.lo)));
  CHECK(v.xlim.lo <= 0.0);
  CHECK(v.xlim.hi >= 1.0);
}
