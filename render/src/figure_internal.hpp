#pragma once
// Internal: figure layout (shared by drawing and panel_view) and drawing into a cairo_t.

#include <cairo.h>

#include <optional>
#include <string>
#include <vector>

#include <switchyard/render/figure.hpp>

#include "ink_map.hpp"
#include "label_placement.hpp"
#include "legend.hpp"

namespace switchyard::render::detail {

struct PanelGeom {
  double cell_x = 0, cell_y = 0, cell_w = 0, cell_h = 0;
  double ax = 0, ay = 0, aw = 0, ah = 0;  ///< plot area, points, y down
  Range x, y;
  std::vector<double> xticks, yticks;
  int xdec = 0, ydec = 0;
  std::vector<LegendEntry> legend;
  std::optional<Rect> legend_box;  ///< where the legend goes (device points), when it is drawn
  int legend_columns = 1;
  InkMap ink;                      ///< the items' ink on the plot area (empty: not needed)

  Rect area() const { return Rect{ax, ay, aw, ah}; }

  double to_x(double v) const { return ax + (v - x.lo) / (x.hi - x.lo) * aw; }
  double to_y(double v) const { return ay + (y.hi - v) / (y.hi - y.lo) * ah; }
};

/// Lay out all panels; `cr` is used for text measurement only.
std::vector<PanelGeom> layout_figure(cairo_t* cr, const Figure& fig);

/// Paint the panel's items except texts (clipping is the caller's).
void paint_items(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g);
/// The ink that paint_items leaves on the plot area.
InkMap ink_map(const Figure& fig, const Axes& ax, const PanelGeom& g);
/// The panel's texts where their authors put them, in item order.
std::vector<LabelRequest> text_requests(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g);

/// Draw the whole figure in points (the caller scales for raster output). `px_per_pt` is the
/// raster resolution used for 3-D scenes.
void draw_figure(cairo_t* cr, const Figure& fig, double px_per_pt);

/// Tick label text, "−" (U+2212) for negative numbers.
std::string tick_label(double v, int decimals);
/// Decimals needed to print ticks with this step.
int tick_decimals(double step);
/// Dash pattern and caps of a style on the current path's context.
void apply_line(cairo_t* cr, const Style& s);
void apply_dash(cairo_t* cr, Dash d, double width);

/// Draw a 3-D scene panel into the rectangle (points); defined in scene3d.cpp. The legend may
/// use the wider horizontal range [legend_x, legend_x + legend_w] (the panel's cell: the room
/// kept left of the scene for the vertical axis's labels is mostly empty above them).
void draw_scene_panel(cairo_t* cr, const Scene3D& scene, const Camera& cam, double x, double y,
                      double w, double h, double px_per_pt, const Figure& fig, double legend_x,
                      double legend_w);

}  // namespace switchyard::render::detail
