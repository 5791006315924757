#pragma once
// Drawing calls: each appends one item to a panel (data coordinates). Throw
// std::invalid_argument on malformed input (too few points, mismatched sizes, negative sizes).

#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/render/figure.hpp>

namespace switchyard::render {

/// A polygon (at least 3 points), filled with style.fill and outlined with style.line.
void fill_polygon(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style);
/// The box [lo, hi]; bounds may be +-infinity (clipped to the view and marked unbounded).
void draw_box(Axes& ax, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Style& style);
/// The disc of the Euclidean norm around `center` (an ellipse on screen unless equal_aspect).
void draw_ball(Axes& ax, const Eigen::Vector2d& center, double radius, const Style& style);
/// The axis-aligned ellipse with half-axes rx, ry.
void draw_ellipse(Axes& ax, const Eigen::Vector2d& center, double rx, double ry,
                  const Style& style);
/// A curve through (xs[k], ys[k]); sizes must agree.
void plot_curve(Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys,
                const Style& style);
void plot_curve(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style);
/// Markers only (style.marker must not be None).
void scatter(Axes& ax, std::vector<Eigen::Vector2d> points, const Style& style);
void arrow(Axes& ax, const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Style& style,
           double head_pt = 6.0);
void text(Axes& ax, const Eigen::Vector2d& at, std::string markup, Anchor anchor = Anchor::Center,
          double size_pt = 0.0, Color color = black);
/// Show a 3-D scene in the panel (replaces the 2-D content); the panel title stays.
void show_scene(Axes& ax, Scene3D scene, const Camera& camera);

}  // namespace switchyard::render
