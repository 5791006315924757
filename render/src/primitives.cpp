// Internal: the drawing primitives shared by panels and legends.
#include "primitives.hpp"

#include "figure_internal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace switchyard::render::detail {
namespace {

constexpr double kPi = std::numbers::pi;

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

}  // namespace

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

}  // namespace switchyard::render::detail
