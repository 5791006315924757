// Tests of the paper's figures: the building blocks (projections, tube sets, the graph spec) on
// known data, and the figures' content (pixels where the computed sets must land, stable bytes)
// on the fast data set (modes without the remainder fixed point, a short tube).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>

#include <switchyard/figures/paper_data.hpp>
#include <switchyard/figures/paper_figures.hpp>
#include <switchyard/graph/execute.hpp>
#include <switchyard/helicopter/controller.hpp>
#include <switchyard/helicopter/parameters.hpp>
#include <switchyard/render/color.hpp>
#include <switchyard/render/output.hpp>
#include <switchyard/render/style.hpp>

namespace fg = switchyard::figures;
namespace r = switchyard::render;
namespace h = switchyard::helicopter;
using switchyard::Ball;
using switchyard::Box;

namespace {

const fg::PaperData& fast_data() {
  static const fg::PaperData d = fg::compute_paper_data(fg::DataOptions::fast());
  return d;
}

// The colour of the figure's pixel under data point p of panel `panel`, rendered at 72 dpi.
r::Color pixel_at(const r::Figure& fig, const r::Image& img, int panel, Eigen::Vector2d p) {
  const r::PanelView v = r::panel_view(fig, panel);
  const Eigen::Vector2d q = v.to_figure(p);
  const int x = static_cast<int>(std::floor(q(0)));
  const int y = static_cast<int>(std::floor(q(1)));
  REQUIRE(x >= 0);
  REQUIRE(y >= 0);
  REQUIRE(x < img.width);
  REQUIRE(y < img.height);
  return img.at(x, y);
}

// A translucent fill over white.
r::Color over_white(r::Color c) {
  return r::Color{c.r * c.a + (1 - c.a), c.g * c.a + (1 - c.a), c.b * c.a + (1 - c.a), 1.0};
}

bool near(r::Color a, r::Color b, double tol = 0.03) {
  return std::abs(a.r - b.r) < tol && std::abs(a.g - b.g) < tol && std::abs(a.b - b.b) < tol;
}

}  // namespace

TEST_CASE("project_product: the paper's initial sets projected exactly") {
  const auto c1 = h::make_controller(h::ModeKind::Hover);
  const auto hover = h::paper_mode_without_remainder(h::ModeKind::Hover, c1);
  const auto c2 = h::make_controller(h::ModeKind::Cruise);
  const auto cruise = h::paper_mode_without_remainder(h::ModeKind::Cruise, c2);

  const auto s1 = fg::project_product(fg::initial_set(hover, Eigen::Vector2d(1.0, -2.0)), {h::PX, h::VX});
  REQUIRE(std::holds_alternative<Ball>(s1));
  CHECK(std::get<Ball>(s1).radius() == doctest::Approx(4.0));
  CHECK(std::get<Ball>(s1).center()(0) == doctest::Approx(1.0));
  CHECK(std::get<Ball>(s1).center()(1) == doctest::Approx(0.0));
  const auto s1z = fg::project_product(fg::initial_set(hover, Eigen::Vector2d(1.0, -2.0)), {h::PZ, h::VZ});
  CHECK(std::get<Ball>(s1z).center()(0) == doctest::Approx(-2.0));

  // Two discs in different blocks: their product projects to the box [-4, 4]^2 on (v_x, v_z).
  const auto s1v = fg::project_product(fg::initial_set(hover, Eigen::Vector2d(0.0, 0.0)), {h::VX, h::VZ});
  REQUIRE(std::holds_alternative<Box>(s1v));
  CHECK(std::get<Box>(s1v).lower()(0) == doctest::Approx(-4.0));
  CHECK(std::get<Box>(s1v).upper()(1) == doctest::Approx(4.0));

  // Cruise leaves p_x free: an unbounded strip in (p_x, v_x).
  const auto s2 = fg::project_product(fg::initial_set(cruise, Eigen::Vector2d(2.0, 0.0)), {h::PX, h::VX});
  REQUIRE(std::holds_alternative<Box>(s2));
  const Box& b = std::get<Box>(s2);
  CHECK(std::isinf(b.lower()(0)));
  CHECK(std::isinf(b.upper()(0)));
  CHECK(b.lower()(1) == doctest::Approx(-3.5));
  CHECK(b.upper()(1) == doctest::Approx(3.5));

  CHECK_THROWS_AS(fg::project_product(fg::initial_set(cruise, Eigen::Vector2d(2.0, 0.0)), {0, 9}), std::invalid_argument);
  CHECK(fg::tracked_position(cruise, h::PX) == std::nullopt);
  CHECK(fg::tracked_position(cruise, h::VX).value() == 0);
  CHECK(fg::tracked_position(hover, h::VX).value() == 1);
}

TEST_CASE("graph_spec: clusters, submodes, primes on self-transitions, links as secondary edges") {
  // Three modes, transitions (0,1), (1,1), (1,2): R^ij products over 1-D boxes that intersect.
  const Box any(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  std::vector<switchyard::reach::PairAnalysis> pairs(9);
  for (auto& p : pairs) {
    p.verdict = switchyard::reach::Consistency::NotConsistent;
    p.shape = switchyard::reach::ProductShape::Empty;
    p.reason = "test";
  }
  for (auto [i, j] : {std::pair{0, 1}, std::pair{1, 1}, std::pair{1, 2}}) {
    auto& p = pairs[static_cast<std::size_t>(3 * i + j)];
    p.verdict = switchyard::reach::Consistency::Consistent;
    p.shape = switchyard::reach::ProductShape::Product;
    p.from_refs = any;
    p.to_refs = any;
  }
  const auto g = switchyard::graph::consistent_graph({"a", "b", "c"}, pairs);
  const r::GraphSpec spec = fg::graph_spec(g);
  CHECK(spec.clusters.size() == 3);
  CHECK(spec.clusters[1].label == "q_2: b");
  REQUIRE(spec.nodes.size() == 6);
  CHECK(spec.nodes[0].label == "q_1^{12}");
  CHECK(spec.nodes[1].label == "q_2^{12}");
  CHECK(spec.nodes[1].cluster == 1);
  CHECK(spec.nodes[3].label == "q_2^{22\u2032}");
  std::size_t primary = 0, secondary = 0;
  for (const auto& e : spec.edges) (e.kind == r::EdgeKind::Primary ? primary : secondary) += 1;
  CHECK(primary == 3);
  CHECK(secondary == g.link_count());
  CHECK(secondary >= 3);  // entry(0,1) -> exit(1,1), exit(1,2); entry(1,1) -> exit(1,1), exit(1,2)
}

TEST_CASE("fast data: the tube of hover starts around S_1(r_1) and ends inside S_2; the plan runs to q3") {
  const fg::PaperData& d = fast_data();
  const auto& hover = d.modes[0];
  const auto z0 = switchyard::reach::state_set_at(hover.tube, 0, d.r1);
  const auto rx = fg::coordinate_range(z0, 0);
  const auto rv = fg::coordinate_range(z0, 1);
  CHECK(rx[0] <= -4.0);
  CHECK(rx[1] >= 4.0);
  CHECK(rv[1] >= 4.0);
  CHECK(rv[1] < 4.2);  // the 16-gon outer polygon of the disc, not a box of the whole tube
  // The linearised tube converges: late in the tube the v_x extent is far smaller than at t = 0.
  const auto zl = switchyard::reach::state_set_at(hover.tube, hover.tube.size() - 1, d.r1);
  const auto vl = fg::coordinate_range(zl, 1);
  CHECK(vl[1] - vl[0] < 0.5 * (rv[1] - rv[0]));
  // Where the figures say the tube is inside S_2(r_2), its v_x extent is inside (-3.5, 3.5).
  if (d.inside12) {
    const auto vs = fg::coordinate_range(switchyard::reach::state_set_at(hover.tube, *d.inside12, d.r1), 1);
    CHECK(vs[0] > -3.5);
    CHECK(vs[1] < 3.5);
  }
  // At t = 0 the tube is not inside S_2 (the disc reaches |v_x| = 4).
  CHECK_FALSE(d.inside12 == std::optional<std::size_t>(0));
  CHECK(fg::sample_at(hover.tube, -1.0) == 0);
  CHECK(fg::sample_at(hover.tube, 1e9) == hover.tube.size() - 1);

  const auto& res = d.run.result;
  REQUIRE(res.switch_times.size() == 2);
  CHECK(switchyard::graph::in_initial_set(d.modes[2].mode, d.r3, res.switch_states[1]));
  CHECK(res.states.front()(h::PX) == doctest::Approx(-2.0));
}

TEST_CASE("figures: the sets of Fig. 4 land where the data says, and the bytes are stable") {
  const fg::PaperData& d = fast_data();
  const r::Figure fig = fg::figure4(d);
  const r::Image img = r::rasterize(fig, 72.0);
  // S_1(r_1) = B(0, 4) lies over the strip S_2 (|v_x| < 3.5): at the origin both fills show;
  // at (5, 0) only S_2's; at (-5, -5.5) nothing (white); at (-1.3, -3.62) only S_1's.
  const r::Color s1 = r::set_style(0).fill;
  const r::Color s2 = r::set_style(1).fill;
  CHECK(near(pixel_at(fig, img, 0, {5.0, 0.3}), over_white(s2)));
  CHECK(near(pixel_at(fig, img, 0, {-5.0, -5.5}), r::white));
  CHECK(near(pixel_at(fig, img, 0, {-1.3, -3.62}), over_white(s1)));
  CHECK_FALSE(near(pixel_at(fig, img, 0, {0.3, 0.3}), over_white(s2)));
  // Panel (b): every set stops below v_z = 4 away from the disc, so (5, 4.7) is white.
  CHECK(near(pixel_at(fig, img, 1, {5.0, 4.7}), r::white));

  for (r::Format f : {r::Format::Svg, r::Format::Pdf, r::Format::Png}) {
    const std::string a = r::render_bytes(fig, f);
    const std::string b = r::render_bytes(fg::figure4(d), f);
    CHECK(a == b);
    CHECK(a.size() < 300u * 1024u);
  }
  const std::string svg = r::render_bytes(fig, r::Format::Svg);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(r::render_bytes(fig, r::Format::Pdf).rfind("%PDF", 0) == 0);
}

TEST_CASE("figures: Fig. 1, 3, 5 and 7 build from the fast data, the tube lies inside S_2's band at t*") {
  const fg::PaperData& d = fast_data();
  CHECK_NOTHROW(fg::figure1(d));
  CHECK_NOTHROW(fg::figure3(d));
  CHECK_NOTHROW(fg::figure5a(d));
  CHECK_NOTHROW(fg::figure5b(d));
  CHECK_NOTHROW(fg::figure7_time_series(d));
  CHECK_THROWS_AS(fg::figure6(d), std::runtime_error);  // no graph in the fast data
  const std::string readme = fg::readme_text(d);
  for (const auto& info : fg::paper_figure_list()) CHECK(readme.find(info.stem) != std::string::npos);
  CHECK(fg::paper_figure_list().size() == 8);
}
