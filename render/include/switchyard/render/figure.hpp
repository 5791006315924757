#pragma once
// A figure: a grid of panels (Axes), each holding drawn items in data coordinates.
// Build it with make_figure() and the free functions of draw.hpp, write it with save().

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include <switchyard/render/scene3d.hpp>
#include <switchyard/render/style.hpp>
#include <switchyard/render/text.hpp>

namespace switchyard::render {

/// A closed interval [lo, hi] of data coordinates, lo < hi.
struct Range {
  double lo = 0.0;
  double hi = 1.0;
  friend bool operator==(const Range&, const Range&) = default;
};

/// A filled and/or outlined closed polygon (any orientation, simple or not: even-odd fill).
struct PolygonItem {
  std::vector<Eigen::Vector2d> points;
  Style style;
};
/// An axis-aligned ellipse (a disc when rx == ry), drawn exactly (not as a polygon).
struct EllipseItem {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double rx = 1.0;
  double ry = 1.0;
  Style style;
};
/// An axis-aligned box [lo, hi]; bounds may be +-infinity: the box is then clipped to the view,
/// its open sides carry outward arrows and its legend entry the note "(unbounded)".
struct BoxItem {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Ones();
  Style style;
};
/// A polyline with optional markers; a NaN point breaks the line.
struct CurveItem {
  std::vector<Eigen::Vector2d> points;
  Style style;
};
/// An arrow from `from` to `to` (data coordinates), head of `head` points.
struct ArrowItem {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Ones();
  Style style;
  double head = 6.0;
};
/// A text (markup, see text.hpp) at a data point, shifted by `offset` points (x right, y up).
/// Texts are drawn above the other items; one that would overlap an earlier text or the legend
/// moves to the nearest free spot with the least data beneath, joined to its point by a thin
/// leader line when it moved away from it.
struct TextItem {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  std::string text;
  Anchor anchor = Anchor::Center;
  double size = 0.0;  ///< points; 0 = the figure's font size
  Color color = black;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  Color background = transparent;  ///< box painted behind the text (alpha 0 = none)
};

using Item = std::variant<PolygonItem, EllipseItem, BoxItem, CurveItem, ArrowItem, TextItem>;

/// Best: inside the plot area where the legend covers no data and no text; if there is no such
/// spot, right of the plot area (the panel's plot area narrows to make room). Outside: always
/// right of the plot area. The corners: there, whatever lies beneath.
enum class LegendPosition { None, Best, UpperRight, UpperLeft, LowerLeft, LowerRight, Outside };

/// One panel. Limits left empty are chosen from the data and widened to round tick values.
struct Axes {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::optional<Range> xlim;
  std::optional<Range> ylim;
  bool grid = false;
  bool equal_aspect = false;  ///< one data unit is as long on both axes (limits are widened)
  bool frame = true;          ///< axis lines, ticks and tick labels; off for graph drawings
  LegendPosition legend = LegendPosition::Best;
  std::vector<Item> items;
  /// A 3-D scene fills the panel instead of the 2-D items (see scene3d.hpp).
  std::optional<Scene3D> scene;
  Camera camera;
};

/// A figure of rows x cols panels (row-major in `panels`), size in points (1/72 inch).
struct Figure {
  double width = 360.0;
  double height = 270.0;
  int rows = 1;
  int cols = 1;
  std::string title;
  double font_size = 9.0;
  std::string font_family = "DejaVu Sans";
  Color background = white;
  std::vector<Axes> panels;

  /// The panel at (row, col); throws std::out_of_range.
  Axes& at(int row, int col);
  const Axes& at(int row, int col) const;
};

/// A figure with rows x cols empty panels; throws std::invalid_argument unless rows, cols >= 1
/// and the size is positive.
Figure make_figure(int rows = 1, int cols = 1, double width_pt = 360.0, double height_pt = 270.0);

/// Where a panel's plot area lies in the figure (points, origin top left, y down) and which
/// data limits it shows once the figure is laid out. A data point (x, y) lands at
///   X = area_x + (x - xlim.lo) / (xlim.hi - xlim.lo) * area_w,
///   Y = area_y + (ylim.hi - y) / (ylim.hi - ylim.lo) * area_h.
struct PanelView {
  double area_x = 0.0;
  double area_y = 0.0;
  double area_w = 0.0;
  double area_h = 0.0;
  Range xlim;
  Range ylim;
  /// The figure position (points) of a data point, by the formula above.
  Eigen::Vector2d to_figure(const Eigen::Vector2d& p) const;
};

/// The laid-out view of panel `index` (row-major); throws std::out_of_range.
PanelView panel_view(const Figure& fig, int index);

/// The ticks (round numbers) that the axis shows for the given limits.
std::vector<double> ticks(Range r, int target_count = 6);
/// Limits that contain [lo, hi] widened to round tick values (for automatic limits).
Range nice_range(double lo, double hi, int target_count = 6);

}  // namespace switchyard::render
