// 3-D scenes (OSMesa) and graph drawings (Graphviz layout).
#include "render_test_util.hpp"

#include <limits>

using namespace rt;
using Eigen::Vector3d;

namespace {
r::Color pix(const r::Image& img, const Eigen::Vector3d& p) {
  return img.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
}
}  // namespace

TEST_CASE("an opaque box appears where the camera projects it") {
  r::Scene3D s;
  s.limits = {std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}};
  s.grid = false;
  r::add_box(s, Vector3d(4, 4, 4), Vector3d(6, 6, 6), r::Color{1, 0, 0, 1}, r::Color{1, 0, 0, 1});
  const r::Camera cam{-60, 25};
  const r::Image img = r::render_scene(s, cam, 200, 200);
  REQUIRE(img.width == 200);
  const Vector3d c = r::project_point(s, cam, 200, 200, Vector3d(5, 5, 5));
  const r::Color at = pix(img, c);
  CHECK_MESSAGE(at.r > 0.7, str(at));
  CHECK(at.g < 0.2);
  // a point of the scene box far from the red box is not red
  const r::Color far = pix(img, r::project_point(s, cam, 200, 200, Vector3d(9, 1, 1)));
  CHECK_FALSE((far.r > 0.7 && far.g < 0.2));
  // the projection is consistent: nearer points have larger depth along the view direction
  const Vector3d a = r::project_point(s, cam, 200, 200, Vector3d(10, 0, 5));  // towards the camera (azimuth -60)
  const Vector3d b = r::project_point(s, cam, 200, 200, Vector3d(0, 10, 5));
  CHECK(a.z() > b.z());
}

TEST_CASE("depth reads correctly: the nearer of two opaque boxes wins, whatever the order") {
  const r::Camera cam{0, 0};  // looking along -x: larger x is nearer
  for (int order = 0; order < 2; ++order) {
    r::Scene3D s;
    s.limits = {std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}};
    const auto near_box = [&] { r::add_box(s, Vector3d(7, 3, 3), Vector3d(8, 7, 7), r::Color{0, 0, 1, 1}, r::Color{0, 0, 1, 1}); };
    const auto far_box = [&] { r::add_box(s, Vector3d(2, 4, 4), Vector3d(3, 6, 6), r::Color{1, 0, 0, 1}, r::Color{1, 0, 0, 1}); };
    if (order == 0) { near_box(); far_box(); } else { far_box(); near_box(); }
    const r::Image img = r::render_scene(s, cam, 160, 160);
    const r::Color c = pix(img, r::project_point(s, cam, 160, 160, Vector3d(5, 5, 5)));
    CHECK_MESSAGE(c.b > 0.6, "order ", order, " ", str(c));
    CHECK(c.r < 0.2);
  }
}

TEST_CASE("translucent boxes show what is behind them") {
  const r::Camera cam{0, 0};
  r::Scene3D s;
  s.limits = {std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}, std::array<double, 2>{0, 10}};
  s.grid = false;
  r::add_point(s, Vector3d(2, 5, 5), r::Color{1, 0, 0, 1}, 20.0);  // behind
  r::add_box(s, Vector3d(6, 3, 3), Vector3d(8, 7, 7), r::Color{0, 0, 1, 0.4}, r::Color{0, 0, 1, 0});
  const r::Image img = r::render_scene(s, cam, 160, 160);
  const r::Color c = pix(img, r::project_point(s, cam, 160, 160, Vector3d(5, 5, 5)));
  CHECK_MESSAGE(c.r > 0.25, str(c));  // the red point shows through
  CHECK(c.b > 0.25);                  // tinted by the blue box
  const r::Color beside = pix(img, r::project_point(s, cam, 160, 160, Vector3d(5, 4, 4)));
  CHECK(beside.r < 0.75);  // box over the light wall: blue tint, no red
  CHECK(beside.b > beside.r);
}

TEST_CASE("a scene panel in a figure draws its labels and is deterministic") {
  r::Scene3D s;
  s.xlabel = "p_x";
  s.ylabel = "p_z";
  s.zlabel = "\\dot{p}_x";
  r::add_line(s, {{0, 0, 0}, {1, 2, 3}}, r::black, 2.0, "line");
  r::Figure f = r::make_figure(1, 3, 450, 150);
  for (int i = 0; i < 3; ++i) r::show_scene(f.at(0, i), s, r::Camera{-60.0 + 40 * i, 20});
  const r::Image a = r::rasterize(f, 72), b = r::rasterize(f, 72);
  CHECK(a.rgba == b.rgba);
  int dark = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    if (a.rgba[i] < 80) ++dark;
  CHECK(dark > 200);
}

TEST_CASE("graph layout keeps nodes in their clusters and edges between their nodes") {
  r::GraphSpec g;
  g.clusters = {{"a", "q_1 Hover"}, {"b", "q_2 Cruise"}};
  g.nodes = {{"a12", "q_1^{12}", 0}, {"b12", "q_2^{12}", 1}, {"b23", "q_2^{23}", 1}, {"free", "x", -1}};
  g.edges = {{"a12", "b12", r::EdgeKind::Primary, "", true},
             {"b12", "b23", r::EdgeKind::Secondary, "", true},
             {"b23", "free", r::EdgeKind::Primary, "go", true}};
  const r::GraphLayout L = r::layout_graph(g);
  REQUIRE(L.nodes.size() == 4);
  REQUIRE(L.clusters.size() == 2);
  REQUIRE(L.edges.size() == 3);
  CHECK(L.width > 0);
  CHECK(L.height > 0);
  for (const auto& n : L.nodes) {
    CHECK(n.width > n.height);
    if (n.cluster < 0) continue;
    const auto& c = L.clusters[static_cast<std::size_t>(n.cluster)];
    CHECK(n.center.x() - 0.5 * n.width >= c.lo.x() - 1e-6);
    CHECK(n.center.x() + 0.5 * n.width <= c.hi.x() + 1e-6);
    CHECK(n.center.y() - 0.5 * n.height >= c.lo.y() - 1e-6);
    CHECK(n.center.y() + 0.5 * n.height <= c.hi.y() + 1e-6);
  }
  // clusters do not overlap
  const auto& c0 = L.clusters[0];
  const auto& c1 = L.clusters[1];
  CHECK((c0.hi.x() <= c1.lo.x() || c1.hi.x() <= c0.lo.x() || c0.hi.y() <= c1.lo.y() || c1.hi.y() <= c0.lo.y()));
  for (const auto& e : L.edges) {
    REQUIRE(e.bezier.size() >= 4);
    CHECK((e.bezier.size() - 1) % 3 == 0);
    CHECK(e.has_head);
    const auto& from = L.nodes[static_cast<std::size_t>(e.from)];
    const auto& to = L.nodes[static_cast<std::size_t>(e.to)];
    CHECK((e.bezier.front() - from.center).norm() <= 0.5 * from.width + 2.0);
    CHECK((e.head_tip - to.center).norm() <= 0.5 * to.width + 2.0);
  }
  // deterministic
  const r::GraphLayout L2 = r::layout_graph(g);
  CHECK(L2.nodes[2].center == L.nodes[2].center);
  CHECK(L2.edges[1].bezier == L.edges[1].bezier);
  // drawn: a node centre is white inside a grey cluster
  const r::Figure f = r::graph_figure(L, "G");
  const r::Image img = r::rasterize(f, 144);
  const r::PanelView v = r::panel_view(f, 0);
  const auto& n = L.nodes[1];
  const r::Color inside = pixel_at(img, v, n.center.x() + 0.4 * n.width, n.center.y(), 144);
  CHECK(near(inside, r::white, 0.05));
  const r::Color cl = pixel_at(img, v, L.clusters[1].lo.x() + 2.0, L.clusters[1].lo.y() + 3.0, 144);
  CHECK(near(cl, r::Color{0.92, 0.92, 0.92, 1}, 0.05));

  g.edges.push_back({"a12", "nope", r::EdgeKind::Primary, "", true});
  CHECK_THROWS_AS(r::layout_graph(g), std::invalid_argument);
  g.edges.pop_back();
  g.nodes.push_back({"a12", "dup", -1});
  CHECK_THROWS_AS(r::layout_graph(g), std::invalid_argument);
  g.nodes.back() = {"z", "z", 5};
  CHECK_THROWS_AS(r::layout_graph(g), std::invalid_argument);
}
