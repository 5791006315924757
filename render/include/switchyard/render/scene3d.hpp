#pragma once
// 3-D scenes rendered off-screen with OSMesa (OpenGL, Mesa's software rasteriser).
// A scene is shown in a figure panel (Axes::scene, see figure.hpp and show_scene() in draw.hpp):
// the OpenGL image is composited into the Cairo figure and the axis labels are drawn by Cairo
// at positions projected with the same camera.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/render/color.hpp>
#include <switchyard/render/image.hpp>

namespace switchyard::render {

/// Orthographic camera orbiting the centre of the scene box. Azimuth is measured in the x-y
/// plane from the +x axis, elevation from that plane towards +z (degrees).
struct Camera {
  double azimuth = -60.0;
  double elevation = 25.0;
};

/// A polyline in 3-D drawn as a constant-width line (`tube` false) or a shaded tube (`tube`
/// true) of diameter `width` points. A NaN point breaks it.
struct Line3D {
  std::vector<Eigen::Vector3d> points;
  Color color = black;
  double width = 1.5;
  bool tube = false;
  std::string label;  ///< legend entry (markup) when non-empty
};

/// A right prism: the convex polygon `base` (coordinates along axes base_axes[0], base_axes[1])
/// extruded along the remaining axis over [extrude_lo, extrude_hi]. A box is a prism with a
/// rectangular base. Bounds may be infinite: the prism is clipped to the scene limits.
/// Faces with fill.a < 1 are translucent and drawn back to front.
struct Prism3D {
  std::vector<Eigen::Vector2d> base;
  std::array<int, 2> base_axes{0, 1};
  double extrude_lo = 0.0;
  double extrude_hi = 1.0;
  Color fill{0.5, 0.5, 0.5, 0.3};
  Color edge = black;
  double edge_width = 0.8;
  std::string label;
};

/// A marker (a small shaded sphere) at a point, `size` points across.
struct Point3D {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  Color color = black;
  double size = 5.0;
  std::string label;
};

/// A 3-D scene. Limits left empty come from the data (widened to round ticks). Each axis is
/// scaled to the same length on screen unless equal_aspect is set (then one data unit has one
/// length on all three axes).
struct Scene3D {
  std::string xlabel;
  std::string ylabel;
  std::string zlabel;
  std::array<std::optional<std::array<double, 2>>, 3> limits{};
  bool equal_aspect = false;
  bool grid = true;  ///< grid lines at the ticks on the three back walls
  std::vector<Line3D> lines;
  std::vector<Prism3D> prisms;
  std::vector<Point3D> points;
};

void add_line(Scene3D& s, std::vector<Eigen::Vector3d> points, Color c, double width = 1.5,
              std::string label = {});
void add_tube(Scene3D& s, std::vector<Eigen::Vector3d> points, Color c, double diameter = 3.0,
              std::string label = {});
/// The box [lo, hi] (bounds may be infinite) as a translucent prism.
void add_box(Scene3D& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Color fill,
             Color edge = black, std::string label = {});
void add_prism(Scene3D& s, std::vector<Eigen::Vector2d> base, std::array<int, 2> base_axes,
               double lo, double hi, Color fill, Color edge = black, std::string label = {});
void add_point(Scene3D& s, const Eigen::Vector3d& at, Color c, double size = 5.0,
               std::string label = {});

/// The scene's limits per axis after automatic choice (what the axes show).
std::array<std::array<double, 2>, 3> scene_limits(const Scene3D& s);

/// Render the scene alone (no labels) into a width x height image with the given camera, on
/// an opaque `background`. `px_per_pt` converts the line widths (points) to pixels.
/// Throws std::runtime_error when no OSMesa context can be created.
Image render_scene(const Scene3D& s, const Camera& cam, int width, int height,
                   double px_per_pt = 1.0, Color background = white);

/// Where a 3-D data point lands in a width x height image rendered by render_scene()
/// (pixels, origin top left, y down), and its depth (larger = nearer the camera).
Eigen::Vector3d project_point(const Scene3D& s, const Camera& cam, int width, int height,
                              const Eigen::Vector3d& p);

}  // namespace switchyard::render
