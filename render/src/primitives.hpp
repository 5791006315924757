#pragma once
// Internal: the drawing primitives shared by panels and legends (device coordinates).

#include <cairo.h>

#include <switchyard/render/color.hpp>
#include <switchyard/render/style.hpp>

namespace switchyard::render::detail {

void set_color(cairo_t* cr, Color c);
bool draws_line(const Style& s);
bool draws_fill(const Style& s);
/// Fill (even-odd) and stroke the current path as the style says; clears the path.
void fill_and_stroke(cairo_t* cr, const Style& s);
void draw_marker(cairo_t* cr, const Style& s, double x, double y);
/// Segment with an arrow head of `head` points at (x1, y1).
void draw_arrow_dev(cairo_t* cr, const Style& s, double x0, double y0, double x1, double y1, double head);

}  // namespace switchyard::render::detail
