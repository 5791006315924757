#include <switchyard/render/draw.hpp>
#include <switchyard/render/draw_sets.hpp>

#include <switchyard/sets/project.hpp>
#include <switchyard/sets/vertices.hpp>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace switchyard::render {

namespace {

template <std::size_t N>
void check_coords(const std::array<Eigen::Index, N>& c, Eigen::Index dim, const char* who) {
  for (Eigen::Index v : c)
    if (v < 0 || v >= dim)
      throw std::invalid_argument(fmt::format("{}: expected coordinates in [0, {}), got {}", who, dim, v));
}

}  // namespace

void draw_set(Axes& ax, const Zonotope& z, const Style& style, Coords2 coords) {
  check_coords(coords, z.dim(), "draw_set(Zonotope)");
  const Zonotope p = project(z, {coords[0], coords[1]});
  std::vector<Eigen::Vector2d> v = vertices_2d(p);
  if (v.size() >= 3) {
    fill_polygon(ax, std::move(v), style);
  } else {
    Style s = style;
    if (v.size() == 1 && s.marker == Marker::None) s.marker = Marker::Circle;
    s.marker_every = 1;
    plot_curve(ax, std::move(v), s);
  }
}

void draw_set(Axes& ax, const Box& b, const Style& style, Coords2 coords) {
  check_coords(coords, b.dim(), "draw_set(Box)");
  draw_box(ax, Eigen::Vector2d(b.lower()[coords[0]], b.lower()[coords[1]]),
           Eigen::Vector2d(b.upper()[coords[0]], b.upper()[coords[1]]), style);
}

void draw_set(Axes& ax, const Ball& b, const Style& style, Coords2 coords) {
  check_coords(coords, b.dim(), "draw_set(Ball)");
  if (coords[0] == coords[1]) throw std::invalid_argument("draw_set(Ball): expected two different coordinates");
  draw_ball(ax, Eigen::Vector2d(b.center()[coords[0]], b.center()[coords[1]]), b.radius(), style);
}

void add_set(Scene3D& s, const Box& b, Color fill, Color edge, std::string label, Coords3 coords) {
  check_coords(coords, b.dim(), "add_set(Box)");
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = b.lower()[coords[static_cast<std::size_t>(k)]];
    hi[k] = b.upper()[coords[static_cast<std::size_t>(k)]];
  }
  add_box(s, lo, hi, fill, edge, std::move(label));
}

void add_set(Scene3D& s, const Zonotope& z, Color fill, Color edge, std::string label, Coords3 coords) {
  check_coords(coords, z.dim(), "add_set(Zonotope)");
  const Zonotope base = project(z, {coords[0], coords[1]});
  std::vector<Eigen::Vector2d> v = vertices_2d(base);
  if (v.size() < 3) throw std::invalid_argument("add_set(Zonotope): the base projection is degenerate (not a polygon)");
  const Eigen::Index c = coords[2];
  const double r = z.generators().row(c).cwiseAbs().sum();
  add_prism(s, std::move(v), {0, 1}, z.center()[c] - r, z.center()[c] + r, fill, edge, std::move(label));
}

}  // namespace switchyard::render
