// Drawing a laid-out figure into a cairo_t (points).
#include "figure_internal.hpp"
#include "primitives.hpp"
#include "text_layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

namespace switchyard::render::detail {
namespace {

constexpr double kPi = std::numbers::pi;

struct Painter {
  cairo_t* cr;
  const Figure& fig;
  const PanelGeom& g;

  double X(double v) const { return g.to_x(v); }
  double Y(double v) const { return g.to_y(v); }
  void operator()(const PolygonItem& p) {
    if (p.points.size() < 2) return;
    for (std::size_t i = 0; i < p.points.size(); ++i) {
      const double x = X(p.points[i].x()), y = Y(p.points[i].y());
      if (i == 0) cairo_move_to(cr, x, y);
      else cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
    fill_and_stroke(cr, p.style);
  }

  void operator()(const EllipseItem& e) {
    const double sx = g.aw / (g.x.hi - g.x.lo), sy = g.ah / (g.y.hi - g.y.lo);
    cairo_save(cr);
    cairo_translate(cr, X(e.center.x()), Y(e.center.y()));
    cairo_scale(cr, e.rx * sx, e.ry * sy);
    cairo_new_sub_path(cr);
    cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
    cairo_restore(cr);
    fill_and_stroke(cr, e.style);
  }

  void operator()(const BoxItem& b) {
    // Infinite (or off-view) bounds are replaced by a value just outside the view.
    const double mx = 0.02 * (g.x.hi - g.x.lo), my = 0.02 * (g.y.hi - g.y.lo);
    const double x0 = std::max(b.lo.x(), g.x.lo - mx), x1 = std::min(b.hi.x(), g.x.hi + mx);
    const double y0 = std::max(b.lo.y(), g.y.lo - my), y1 = std::min(b.hi.y(), g.y.hi + my);
    const bool open[4] = {std::isinf(b.lo.x()), std::isinf(b.hi.x()), std::isinf(b.lo.y()),
                          std::isinf(b.hi.y())};
    const bool unbounded = open[0] || open[1] || open[2] || open[3];
    if (x1 < x0 || y1 < y0) return;
    const double X0 = X(x0), X1 = X(x1), Y0 = Y(y0), Y1 = Y(y1);
    if (draws_fill(b.style)) {
      cairo_rectangle(cr, X0, Y1, X1 - X0, Y0 - Y1);
      set_color(cr, b.style.fill);
      cairo_fill(cr);
    }
    if (draws_line(b.style)) {
      apply_line(cr, b.style);
      // sides: left (x0), right (x1), bottom (y0), top (y1); open sides are not outlined
      if (!open[0]) { cairo_move_to(cr, X0, Y0); cairo_line_to(cr, X0, Y1); }
      if (!open[1]) { cairo_move_to(cr, X1, Y0); cairo_line_to(cr, X1, Y1); }
      if (!open[2]) { cairo_move_to(cr, X0, Y0); cairo_line_to(cr, X1, Y0); }
      if (!open[3]) { cairo_move_to(cr, X0, Y1); cairo_line_to(cr, X1, Y1); }
      cairo_stroke(cr);
    }
    if (unbounded) {
      // Outward arrows at the view edge, in the middle of the visible part of each open side.
      Style a = b.style;
      a.dash = Dash::Solid;
      a.line_width = std::max(1.0, b.style.line_width);
      if (a.line.a <= 0.0) a.line = with_alpha(b.style.fill, 1.0);
      const double vx0 = std::max(X0, g.ax), vx1 = std::min(X1, g.ax + g.aw);
      const double vy0 = std::min(Y0, g.ay + g.ah), vy1 = std::max(Y1, g.ay);
      const double cx = 0.5 * (vx0 + vx1), cy = 0.5 * (vy0 + vy1);
      const double L = 14.0, in = 2.0;
      if (open[0]) draw_arrow_dev(cr, a, g.ax + in + L, cy, g.ax + in, cy, 6.0);
      if (open[1]) draw_arrow_dev(cr, a, g.ax + g.aw - in - L, cy, g.ax + g.aw - in, cy, 6.0);
      if (open[2]) draw_arrow_dev(cr, a, cx, g.ay + g.ah - in - L, cx, g.ay + g.ah - in, 6.0);
      if (open[3]) draw_arrow_dev(cr, a, cx, g.ay + in + L, cx, g.ay + in, 6.0);
    }
  }

  void operator()(const CurveItem& c) {
    bool pen = false;
    std::size_t valid = 0;
    for (const auto& p : c.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        pen = false;
        continue;
      }
      ++valid;
      const double x = X(p.x()), y = Y(p.y());
      if (pen) cairo_line_to(cr, x, y);
      else cairo_move_to(cr, x, y);
      pen = true;
    }
    if (draws_line(c.style) && valid >= 2) {
      apply_line(cr, c.style);
      cairo_stroke(cr);
    }
    cairo_new_path(cr);
    if (c.style.marker != Marker::None && !c.points.empty()) {
      std::size_t every = c.style.marker_every > 0 ? static_cast<std::size_t>(c.style.marker_every)
                                                   : std::max<std::size_t>(1, c.points.size() / 12);
      for (std::size_t i = 0; i < c.points.size(); i += every) {
        const auto& p = c.points[i];
        if (std::isfinite(p.x()) && std::isfinite(p.y())) draw_marker(cr, c.style, X(p.x()), Y(p.y()));
      }
    }
  }

  void operator()(const ArrowItem& a) {
    draw_arrow_dev(cr, a.style, X(a.from.x()), Y(a.from.y()), X(a.to.x()), Y(a.to.y()), a.head);
  }

  void operator()(const TextItem&) {}  // texts are placed after all items (draw_texts)
};

double text_size(const Figure& fig, const TextItem& t) { return t.size > 0.0 ? t.size : fig.font_size; }

// The panel's texts, placed off each other and off the legend (label_placement.hpp).
void draw_texts(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g) {
  const std::vector<LabelRequest> asked = text_requests(cr, fig, ax, g);
  if (asked.empty()) return;
  std::vector<Rect> obstacles;
  if (g.legend_box && g.legend_box->overlaps(g.area())) obstacles.push_back(*g.legend_box);
  const std::vector<Rect> boxes = place_labels(asked, obstacles, g.area(), g.ink);
  std::size_t i = 0;
  for (const Item& it : ax.items) {
    const auto* t = std::get_if<TextItem>(&it);
    if (!t) continue;
    const Rect& b = boxes[i];
    if (needs_leader(b, asked[i].px, asked[i].py)) {
      const double cx = std::clamp(asked[i].px, b.x, b.right()), cy = std::clamp(asked[i].py, b.y, b.bottom());
      cairo_move_to(cr, asked[i].px, asked[i].py);
      cairo_line_to(cr, cx, cy);
      cairo_set_source_rgba(cr, t->color.r, t->color.g, t->color.b, 0.6 * t->color.a);
      cairo_set_line_width(cr, 0.5);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_stroke(cr);
    }
    draw_text(cr, t->text, text_size(fig, *t), fig.font_family, b.x, b.y, Anchor::TopLeft, t->color, 0.0,
              t->background);
    ++i;
  }
}

void draw_frame(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g) {
  const double fs = fig.font_size;
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, g.ax, g.ay, g.aw, g.ah);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.7);
  double ytick_w = 0.0;
  for (double v : g.xticks) {
    const double x = g.to_x(v);
    cairo_move_to(cr, x, g.ay + g.ah);
    cairo_line_to(cr, x, g.ay + g.ah + 3.5);
    cairo_stroke(cr);
    draw_text(cr, tick_label(v, g.xdec), fs, fig.font_family, x, g.ay + g.ah + 3.5 + 2.5, Anchor::Top, black);
  }
  for (double v : g.yticks) {
    const double y = g.to_y(v);
    cairo_move_to(cr, g.ax, y);
    cairo_line_to(cr, g.ax - 3.5, y);
    cairo_stroke(cr);
    const TextLayout t = draw_text(cr, tick_label(v, g.ydec), fs, fig.font_family, g.ax - 3.5 - 2.5, y,
                                   Anchor::Right, black);
    ytick_w = std::max(ytick_w, t.width);
  }
  if (!ax.xlabel.empty()) {
    const double y = g.ay + g.ah + 3.5 + 2.5 + fs * 0.73 + fs * 0.3 + 3.0;
    draw_text(cr, ax.xlabel, fs * 1.05, fig.font_family, g.ax + 0.5 * g.aw, y, Anchor::Top, black);
  }
  if (!ax.ylabel.empty()) {
    const double x = g.ax - 3.5 - 2.5 - ytick_w - fs * 0.3 - 3.0;
    // rotated by 90 degrees: the text's "bottom" faces the axis
    draw_text(cr, ax.ylabel, fs * 1.05, fig.font_family, x, g.ay + 0.5 * g.ah, Anchor::Bottom, black,
              0.5 * kPi);
  }
}

}  // namespace

void paint_items(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g) {
  Painter p{cr, fig, g};
  for (const Item& it : ax.items) std::visit(p, it);
}

std::vector<LabelRequest> text_requests(cairo_t* cr, const Figure& fig, const Axes& ax, const PanelGeom& g) {
  std::vector<LabelRequest> out;
  for (const Item& it : ax.items) {
    const auto* t = std::get_if<TextItem>(&it);
    if (!t) continue;
    const TextLayout lay = layout_text(cr, t->text, text_size(fig, *t), fig.font_family);
    double dx = 0.0, dy = 0.0;
    anchor_offset(lay, t->anchor, dx, dy);
    const double x = g.to_x(t->at.x()) + t->offset.x(), y = g.to_y(t->at.y()) - t->offset.y();
    const Rect box{x + dx, y + dy - lay.ascent, lay.width, lay.ascent + lay.descent};
    out.push_back(LabelRequest{box, g.to_x(t->at.x()), g.to_y(t->at.y())});
  }
  return out;
}

void draw_figure(cairo_t* cr, const Figure& fig, double px_per_pt) {
  const std::vector<PanelGeom> geoms = layout_figure(cr, fig);
  cairo_set_source_rgba(cr, fig.background.r, fig.background.g, fig.background.b, fig.background.a);
  cairo_paint(cr);
  const double fs = fig.font_size;
  if (!fig.title.empty()) {
    draw_text(cr, fig.title, fs * 1.25, fig.font_family, 0.5 * fig.width, 4.0, Anchor::Top, black);
  }
  for (std::size_t k = 0; k < fig.panels.size(); ++k) {
    const Axes& ax = fig.panels[k];
    const PanelGeom& g = geoms[k];
    cairo_save(cr);
    if (!ax.title.empty()) {
      const double cx = ax.scene ? g.cell_x + 0.5 * g.cell_w : g.ax + 0.5 * g.aw;
      draw_text(cr, ax.title, fs * 1.1, fig.font_family, cx, g.cell_y + 3.0, Anchor::Top, black);
    }
    if (ax.scene) {
      draw_scene_panel(cr, *ax.scene, ax.camera, g.ax, g.ay, g.aw, g.ah, px_per_pt, fig, g.cell_x + 2.0,
                       g.ax + g.aw - g.cell_x - 2.0);
      cairo_restore(cr);
      continue;
    }
    if (ax.grid && ax.frame) {
      cairo_set_source_rgb(cr, 0.86, 0.86, 0.86);
      cairo_set_line_width(cr, 0.5);
      for (double v : g.xticks) {
        cairo_move_to(cr, g.to_x(v), g.ay);
        cairo_line_to(cr, g.to_x(v), g.ay + g.ah);
      }
      for (double v : g.yticks) {
        cairo_move_to(cr, g.ax, g.to_y(v));
        cairo_line_to(cr, g.ax + g.aw, g.to_y(v));
      }
      cairo_stroke(cr);
    }
    cairo_save(cr);
    cairo_rectangle(cr, g.ax, g.ay, g.aw, g.ah);
    cairo_clip(cr);
    paint_items(cr, fig, ax, g);
    draw_texts(cr, fig, ax, g);
    cairo_restore(cr);
    if (ax.frame) draw_frame(cr, fig, ax, g);
    if (g.legend_box) draw_legend(cr, fig, g.legend, *g.legend_box, g.legend_columns);
    cairo_restore(cr);
  }
}

}  // namespace switchyard::render::detail
