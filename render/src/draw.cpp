#include <switchyard/render/draw.hpp>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace switchyard::render {

namespace {
void require_finite(const std::vector<Eigen::Vector2d>& pts, const char* who) {
  for (const auto& p : pts)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw std::invalid_argument(fmt::format("{}: expected finite points, got ({}, {})", who, p.x(), p.y()));
}
}  // namespace

void fill_polygon(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style) {
  if (points.size() < 3)
    throw std::invalid_argument(fmt::format("fill_polygon: expected at least 3 points, got {}", points.size()));
  require_finite(points, "fill_polygon");
  ax.items.emplace_back(PolygonItem{std::move(points), style});
}

void draw_box(Axes& ax, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Style& style) {
  if (std::isnan(lo.x()) || std::isnan(lo.y()) || std::isnan(hi.x()) || std::isnan(hi.y()) ||
      !(lo.x() <= hi.x()) || !(lo.y() <= hi.y()) || lo.x() == INFINITY || lo.y() == INFINITY ||
      hi.x() == -INFINITY || hi.y() == -INFINITY)
    throw std::invalid_argument(fmt::format("draw_box: expected lo <= hi (no NaN), got [{}, {}] x [{}, {}]",
                                            lo.x(), hi.x(), lo.y(), hi.y()));
  ax.items.emplace_back(BoxItem{lo, hi, style});
}

void draw_ellipse(Axes& ax, const Eigen::Vector2d& center, double rx, double ry, const Style& style) {
  if (!(rx >= 0.0) || !(ry >= 0.0) || !std::isfinite(rx) || !std::isfinite(ry) || !center.allFinite())
    throw std::invalid_argument(
        fmt::format("draw_ellipse: expected a finite centre and radii >= 0, got rx {} ry {}", rx, ry));
  ax.items.emplace_back(EllipseItem{center, rx, ry, style});
}

void draw_ball(Axes& ax, const Eigen::Vector2d& center, double radius, const Style& style) {
  if (!(radius >= 0.0))
    throw std::invalid_argument(fmt::format("draw_ball: expected a radius >= 0, got {}", radius));
  draw_ellipse(ax, center, radius, radius, style);
}

void plot_curve(Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys, const Style& style) {
  if (xs.size() != ys.size())
    throw std::invalid_argument(
        fmt::format("plot_curve: expected as many x as y values, got {} and {}", xs.size(), ys.size()));
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) pts.emplace_back(xs[i], ys[i]);
  ax.items.emplace_back(CurveItem{std::move(pts), style});
}

void plot_curve(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style) {
  ax.items.emplace_back(CurveItem{std::move(points), style});
}

void scatter(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style) {
  if (style.marker == Marker::None)
    throw std::invalid_argument("scatter: expected a style with a marker, got Marker::None");
  Style s = style;
  s.line_width = 0.0;
  s.marker_every = 1;
  s.line.a = style.line.a;
  // a CurveItem without a line: markers only
  CurveItem c{std::move(points), s};
  ax.items.emplace_back(std::move(c));
}

void arrow(Axes& ax, const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Style& style, double head_pt) {
  if (!from.allFinite() || !to.allFinite() || !(head_pt >= 0.0))
    throw std::invalid_argument("arrow: expected finite end points and a head size >= 0");
  ax.items.emplace_back(ArrowItem{from, to, style, head_pt});
}

void text(Axes& ax, const Eigen::Vector2d& at, std::string markup, Anchor anchor, double size_pt, Color color) {
  TextItem t;
  t.at = at;
  t.text = std::move(markup);
  t.anchor = anchor;
  t.size = size_pt;
  t.color = color;
  ax.items.emplace_back(std::move(t));
}

void show_scene(Axes& ax, Scene3D scene, const Camera& camera) {
  ax.scene = std::move(scene);
  ax.camera = camera;
  ax.frame = false;
}

}  // namespace switchyard::render
