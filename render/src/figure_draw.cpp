// Drawing a laid-out figure into a cairo_t (points).
#include "figure_internal.hpp"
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

void set_color(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

bool draws_line(const Style& s) { return s.line.a > 0.0 && s.line_width > 0.0; }
bool draws_fill(const Style& s) { return s.fill.a > 0.0; }

void fill_and_stroke(cairo_t* cr, const Style& s) {
  if (draws_fill(s)) {
    set_color(cr, s.fill);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    if (draws_line(s)) cairo_fill_preserve(cr);
    else cairo_fill(cr);
  }
  if (draws_line(s)) {
    apply_line(cr, s);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
}

void marker_path(cairo_t* cr, Marker m, double x, double y, double size) {
  const double r = 0.5 * size;
  switch (m) {
    case Marker::None: break;
    case Marker::Circle: cairo_new_sub_path(cr); cairo_arc(cr, x, y, r, 0.0, 2.0 * kPi); break;
    case Marker::Square: cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r); break;
    case Marker::Triangle:
      cairo_move_to(cr, x, y - 1.1 * r);
      cairo_line_to(cr, x + 0.95 * r, y + 0.65 * r);
      cairo_line_to(cr, x - 0.95 * r, y + 0.65 * r);
      cairo_close_path(cr);
      break;
    case Marker::Diamond:
      cairo_move_to(cr, x, y - 1.15 * r);
      cairo_line_to(cr, x + 0.8 * r, y);
      cairo_line_to(cr, x, y + 1.15 * r);
      cairo_line_to(cr, x - 0.8 * r, y);
      cairo_close_path(cr);
      break;
    case Marker::Cross:
      cairo_move_to(cr, x - 0.8 * r, y - 0.8 * r); cairo_line_to(cr, x + 0.8 * r, y + 0.8 * r);
      cairo_move_to(cr, x - 0.8 * r, y + 0.8 * r); cairo_line_to(cr, x + 0.8 * r, y - 0.8 * r);
      break;
    case Marker::Plus:
      cairo_move_to(cr, x - r, y); cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r); cairo_line_to(cr, x, y + r);
      break;
  }
}

void draw_marker(cairo_t* cr, const Style& s, double x, double y) {
  if (s.marker == Marker::None) return;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  marker_path(cr, s.marker, x, y, s.marker_size);
  const bool open = s.marker == Marker::Cross || s.marker == Marker::Plus;
  if (!open) {
    set_color(cr, s.marker_filled ? s.line : white);
    cairo_fill_preserve(cr);
  }
  set_color(cr, s.line);
  cairo_set_line_width(cr, open ? std::max(1.0, s.line_width) : 0.8);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void arrow_head(cairo_t* cr, double x0, double y0, double x1, double y1, double head, Color c) {
  const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len <= 0.0) return;
  const double ux = dx / len, uy = dy / len;
  const double w = 0.38 * head;
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * ux + w * uy, y1 - head * uy - w * ux);
  cairo_line_to(cr, x1 - 0.8 * head * ux, y1 - 0.8 * head * uy);
  cairo_line_to(cr, x1 - head * ux - w * uy, y1 - head * uy + w * ux);
  cairo_close_path(cr);
  set_color(cr, c);
  cairo_fill(cr);
}

/// Segment with an arrow head at (x1, y1), device coordinates.
void draw_arrow_dev(cairo_t* cr, const Style& s, double x0, double y0, double x1, double y1, double head) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len <= 0.0) return;
  const double cut = std::min(len, 0.8 * head);
  const double ex = x1 - (x1 - x0) / len * cut, ey = y1 - (y1 - y0) / len * cut;
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, ex, ey);
  apply_line(cr, s);
  cairo_stroke(cr);
  arrow_head(cr, x0, y0, x1, y1, head, s.line);
}

enum class SwatchKind { Area, Line, Arrow };

struct LegendEntry {
  Style style;
  SwatchKind kind = SwatchKind::Line;
  std::string label;
};

struct Painter {
  cairo_t* cr;
  const Figure& fig;
  const PanelGeom& g;
  std::vector<LegendEntry> legend;
  std::vector<std::array<double, 2>> occupied;  // device points of drawn data, for the legend

  double X(double v) const { return g.to_x(v); }
  double Y(double v) const { return g.to_y(v); }
  void occupy(double x, double y) {
    if (x >= g.ax && x <= g.ax + g.aw && y >= g.ay && y <= g.ay + g.ah) occupied.push_back({x, y});
  }

  void add_legend(const Style& s, SwatchKind k, std::string label) {
    if (label.empty()) return;
    for (const LegendEntry& e : legend)
      if (e.label == label && e.style == s) return;
    legend.push_back(LegendEntry{s, k, std::move(label)});
  }

  void operator()(const PolygonItem& p) {
    if (p.points.size() < 2) return;
    for (std::size_t i = 0; i < p.points.size(); ++i) {
      const double x = X(p.points[i].x()), y = Y(p.points[i].y());
      if (i == 0) cairo_move_to(cr, x, y);
      else cairo_line_to(cr, x, y);
      occupy(x, y);
    }
    cairo_close_path(cr);
    fill_and_stroke(cr, p.style);
    add_legend(p.style, SwatchKind::Area, p.style.label);
  }

  void operator()(const EllipseItem& e) {
    const double sx = g.aw / (g.x.hi - g.x.lo), sy = g.ah / (g.y.hi - g.y.lo);
    cairo_save(cr);
    cairo_translate(cr, X(e.center.x()), Y(e.center.y()));
    cairo_scale(cr, e.rx * sx, e.ry * sy);
    cairo_new_sub_path(cr);
    cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
    cairo_restore(cr);
    for (int k = 0; k < 16; ++k) {
      const double t = 2.0 * kPi * k / 16.0;
      occupy(X(e.center.x() + e.rx * std::cos(t)), Y(e.center.y() + e.ry * std::sin(t)));
    }
    fill_and_stroke(cr, e.style);
    add_legend(e.style, SwatchKind::Area, e.style.label);
  }

  void operator()(const BoxItem& b) {
    // Infinite (or off-view) bounds are replaced by a value just outside the view.
    const double mx = 0.02 * (g.x.hi - g.x.lo), my = 0.02 * (g.y.hi - g.y.lo);
    const double x0 = std::max(b.lo.x(), g.x.lo - mx), x1 = std::min(b.hi.x(), g.x.hi + mx);
    const double y0 = std::max(b.lo.y(), g.y.lo - my), y1 = std::min(b.hi.y(), g.y.hi + my);
    const bool open[4] = {std::isinf(b.lo.x()), std::isinf(b.hi.x()), std::isinf(b.lo.y()),
                          std::isinf(b.hi.y())};
    const bool unbounded = open[0] || open[1] || open[2] || open[3];
    if (x1 < x0 || y1 < y0) {
      add_legend(b.style, SwatchKind::Area, b.style.label);
      return;
    }
    const double X0 = X(x0), X1 = X(x1), Y0 = Y(y0), Y1 = Y(y1);
    for (int k = 0; k <= 4; ++k) {
      occupy(X0 + (X1 - X0) * k / 4.0, Y0);
      occupy(X0 + (X1 - X0) * k / 4.0, Y1);
      occupy(X0, Y0 + (Y1 - Y0) * k / 4.0);
      occupy(X1, Y0 + (Y1 - Y0) * k / 4.0);
    }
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
    if (!b.style.label.empty())
      add_legend(b.style, SwatchKind::Area, unbounded ? b.style.label + " (unbounded)" : b.style.label);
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
      occupy(x, y);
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
    add_legend(c.style, SwatchKind::Line, c.style.label);
  }

  void operator()(const ArrowItem& a) {
    draw_arrow_dev(cr, a.style, X(a.from.x()), Y(a.from.y()), X(a.to.x()), Y(a.to.y()), a.head);
    occupy(X(a.from.x()), Y(a.from.y()));
    occupy(X(a.to.x()), Y(a.to.y()));
    add_legend(a.style, SwatchKind::Arrow, a.style.label);
  }

  void operator()(const TextItem& t) {
    const double size = t.size > 0.0 ? t.size : fig.font_size;
    const double x = X(t.at.x()) + t.offset.x(), y = Y(t.at.y()) - t.offset.y();
    draw_text(cr, t.text, size, fig.font_family, x, y, t.anchor, t.color, 0.0, t.background);
    occupy(x, y);
  }

  void draw_legend(LegendPosition pos) {
    if (legend.empty() || pos == LegendPosition::None) return;
    const double fs = fig.font_size * 0.95;
    const double sw = 20.0, gap = 5.0, pad = 4.5, row_gap = 2.5;
    std::vector<TextLayout> ts;
    double w = 0.0, h = pad;
    for (const LegendEntry& e : legend) {
      ts.push_back(layout_text(cr, e.label, fs, fig.font_family));
      w = std::max(w, ts.back().width);
      h += std::max(ts.back().ascent + ts.back().descent, fs * 0.95) + row_gap;
    }
    h += pad - row_gap;
    w += 2 * pad + sw + gap;
    const double m = 5.0;
    const std::array<std::array<double, 2>, 4> corners{{
        {g.ax + g.aw - m - w, g.ay + m},           // upper right
        {g.ax + m, g.ay + m},                      // upper left
        {g.ax + m, g.ay + g.ah - m - h},           // lower left
        {g.ax + g.aw - m - w, g.ay + g.ah - m - h} // lower right
    }};
    std::size_t pick = 0;
    switch (pos) {
      case LegendPosition::UpperRight: pick = 0; break;
      case LegendPosition::UpperLeft: pick = 1; break;
      case LegendPosition::LowerLeft: pick = 2; break;
      case LegendPosition::LowerRight: pick = 3; break;
      default: {
        std::size_t best = occupied.size() + 1;
        for (std::size_t c = 0; c < corners.size(); ++c) {
          std::size_t n = 0;
          for (const auto& p : occupied)
            if (p[0] >= corners[c][0] - 2 && p[0] <= corners[c][0] + w + 2 && p[1] >= corners[c][1] - 2 &&
                p[1] <= corners[c][1] + h + 2)
              ++n;
          if (n < best) { best = n; pick = c; }
        }
      }
    }
    const double lx = corners[pick][0], ly = corners[pick][1];
    cairo_rectangle(cr, lx, ly, w, h);
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.88);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 1.0);
    cairo_set_line_width(cr, 0.5);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
    double y = ly + pad;
    for (std::size_t i = 0; i < legend.size(); ++i) {
      const LegendEntry& e = legend[i];
      const TextLayout& t = ts[i];
      const double rh = std::max(t.ascent + t.descent, fs * 0.95);
      const double cy = y + 0.5 * rh;
      const double sx = lx + pad;
      switch (e.kind) {
        case SwatchKind::Area: {
          cairo_rectangle(cr, sx + 1, cy - 0.3 * rh, sw - 2, 0.6 * rh);
          fill_and_stroke(cr, e.style);
          break;
        }
        case SwatchKind::Line:
          if (draws_line(e.style)) {
            cairo_move_to(cr, sx, cy);
            cairo_line_to(cr, sx + sw, cy);
            apply_line(cr, e.style);
            cairo_stroke(cr);
          }
          draw_marker(cr, e.style, sx + 0.5 * sw, cy);
          break;
        case SwatchKind::Arrow:
          draw_arrow_dev(cr, e.style, sx, cy, sx + sw, cy, 5.0);
          break;
      }
      // baseline so that the text's box is centred on the row
      draw_layout(cr, t, sx + sw + gap, cy + 0.5 * (t.ascent - t.descent), black, fig.font_family);
      y += rh + row_gap;
    }
  }
};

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
    Painter p{cr, fig, g, {}, {}};
    for (const Item& it : ax.items) std::visit(p, it);
    cairo_restore(cr);
    if (ax.frame) draw_frame(cr, fig, ax, g);
    p.draw_legend(ax.legend);
    cairo_restore(cr);
  }
}

}  // namespace switchyard::render::detail
