// render_demo OUTDIR: writes an example of each kind of drawing as PNG, SVG and PDF.
#include <switchyard/render.hpp>
#include <switchyard/sets.hpp>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <vector>

namespace r = switchyard::render;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

r::Figure sets_figure() {
  r::Figure fig = r::make_figure(1, 2, 520, 250);
  fig.title = "Sets and curves";
  r::Axes& a = fig.at(0, 0);
  a.title = "Phase plane";
  a.xlabel = "p_x";
  a.ylabel = "\\dot{p}_x";
  a.grid = true;
  a.xlim = r::Range{-6, 6};
  a.ylim = r::Range{-5, 5};
  r::draw_box(a, Vector2d(-kInf, -3.5), Vector2d(kInf, 3.5), r::set_style(1, "S_2"));
  Eigen::MatrixXd G(3, 3);
  G << 1.5, 1.0, 1.0, 0.3, 0.2, 0.1, -0.5, 2.0, -0.3;
  r::draw_set(a, switchyard::Zonotope(Eigen::Vector3d(0, 9, 0), G), r::set_style(0, "Z (projected)"), {0, 2});
  r::draw_ball(a, Vector2d(-2, 0), 1.5, r::set_style(2, "B(c, 1.5)"));
  std::vector<double> xs, ys;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 0.05;
    xs.push_back(4.5 * std::exp(-0.25 * t) * std::cos(t));
    ys.push_back(4.5 * std::exp(-0.25 * t) * (-std::sin(t) - 0.25 * std::cos(t)));
  }
  r::plot_curve(a, xs, ys, r::series_style(0, "trajectory x(t)"));
  r::arrow(a, Vector2d(4.2, 3.9), Vector2d(4.5, 1.0), r::Style{});
  r::text(a, Vector2d(4.2, 4.0), "x(0)", r::Anchor::Bottom);

  r::Axes& b = fig.at(0, 1);
  b.title = "Time series";
  b.xlabel = "t [s]";
  b.ylabel = "q_1^{12}, \\theta, \\ddot{z}";
  b.grid = true;
  for (int i = 0; i < 4; ++i) {
    std::vector<double> t, y;
    for (int k = 0; k <= 100; ++k) {
      t.push_back(0.5 * k);
      y.push_back(std::exp(-0.05 * (i + 1) * t.back()) * std::cos(0.2 * (i + 1) * t.back()) + 0.3 * i);
    }
    r::plot_curve(b, t, y, r::series_style(i, fmt::format("series {}", i + 1)));
  }
  return fig;
}

r::Figure scene_figure() {
  r::Scene3D s;
  s.xlabel = "p_x";
  s.ylabel = "p_z";
  s.zlabel = "\\dot{p}_x";
  std::vector<Vector3d> traj;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.2;
    traj.emplace_back(-2 + 0.12 * t + 1.5 * std::sin(0.15 * t), 1 - 0.05 * t, 2.0 * std::exp(-0.05 * t) * std::cos(0.3 * t));
  }
  r::add_tube(s, traj, r::palette(0), 3.0, "trajectory");
  r::add_box(s, Vector3d(-3, -1, -1), Vector3d(0, 1.5, 1), r::with_alpha(r::palette(1), 0.3), r::palette(1), "box S_1");
  r::add_prism(s, {{2, -1.5}, {5, -2}, {6, 0}, {3, 0.5}}, {0, 1}, -2.0, 0.5, r::with_alpha(r::palette(3), 0.3),
               r::palette(3), "prism S_2");
  r::add_point(s, traj.front(), r::palette(2), 6.0, "start");
  r::Figure fig = r::make_figure(1, 3, 600, 230);
  fig.title = "A 3-D scene from three view angles";
  const double az[3] = {-60, 20, -100};
  const double el[3] = {25, 40, 10};
  for (int i = 0; i < 3; ++i) {
    r::Axes& ax = fig.at(0, i);
    ax.title = fmt::format("azimuth {}°, elevation {}°", az[i], el[i]);
    r::Scene3D si = s;
    if (i > 0) {  // one legend is enough
      for (auto& l : si.lines) l.label.clear();
      for (auto& p : si.prisms) p.label.clear();
      for (auto& p : si.points) p.label.clear();
    }
    r::show_scene(ax, si, r::Camera{az[i], el[i]});
  }
  return fig;
}

r::Figure graph_fig() {
  r::GraphSpec g;
  const char* names[4] = {"q_1 Hover", "q_2 Cruise", "q_3 Ascend", "q_4 Descend"};
  for (int i = 0; i < 4; ++i) g.clusters.push_back({fmt::format("m{}", i + 1), names[i]});
  const std::vector<std::pair<int, int>> pairs{{1, 2}, {2, 3}, {2, 4}, {3, 2}, {3, 4}, {4, 2}, {4, 3}};
  for (auto [i, j] : pairs) {
    g.nodes.push_back({fmt::format("out{}{}", i, j), fmt::format("q_{}^{{{}{}}}", i, i, j), i - 1});
    g.nodes.push_back({fmt::format("in{}{}", i, j), fmt::format("q_{}^{{{}{}}}", j, i, j), j - 1});
    g.edges.push_back({fmt::format("out{}{}", i, j), fmt::format("in{}{}", i, j), r::EdgeKind::Primary, "", true});
  }
  for (auto [i, j] : pairs)
    for (auto [k, l] : pairs)
      if (k == j && l != i) g.edges.push_back({fmt::format("in{}{}", i, j), fmt::format("out{}{}", k, l), r::EdgeKind::Secondary, "", true});
  const r::GraphLayout L = r::layout_graph(g);
  return r::graph_figure(L, "Clustered graph");
}

void write_all(const r::Figure& f, const std::filesystem::path& dir, const char* name) {
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    const std::filesystem::path p = dir / (std::string(name) + ext);
    r::save(f, p);
    std::cout << p.string() << " " << std::filesystem::file_size(p) << " bytes\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: render_demo OUTDIR\n";
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write_all(sets_figure(), dir, "sets");
    write_all(scene_figure(), dir, "scene3d");
    write_all(graph_fig(), dir, "graph");
  } catch (const std::exception& e) {
    std::cerr << "render_demo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
