#pragma once
// Internal: the markup of text.hpp laid out and drawn with Cairo's toy text API.

#include <cairo.h>

#include <string>
#include <string_view>
#include <vector>

#include <switchyard/render/color.hpp>
#include <switchyard/render/text.hpp>

namespace switchyard::render::detail {

struct TextRun {
  std::string text;
  double size = 0.0;  ///< font size of the run
  double x = 0.0;     ///< pen position relative to the start
  double rise = 0.0;  ///< baseline shift, up positive
  int accent = 0;     ///< 0 none, 1 dot, 2 ddot, 3 bar, 4 hat
  double ink_left = 0.0, ink_right = 0.0, ink_top = 0.0;  ///< ink box (top above baseline)
};

struct TextLayout {
  std::vector<TextRun> runs;
  double width = 0.0;
  double ascent = 0.0;
  double descent = 0.0;
};

/// Font options that make the metrics identical on every surface (no hinting of metrics).
void select_font(cairo_t* cr, std::string_view family);

TextLayout layout_text(cairo_t* cr, std::string_view markup, double size, std::string_view family);

/// Draw with the start of the baseline at (x, y) in the current user space.
void draw_layout(cairo_t* cr, const TextLayout& t, double x, double y, Color color,
                 std::string_view family);

/// Lay out and draw `markup` anchored at (x, y), rotated by `angle` radians (counter-clockwise
/// on screen) about the anchor. Returns the layout.
TextLayout draw_text(cairo_t* cr, std::string_view markup, double size, std::string_view family,
                     double x, double y, Anchor anchor, Color color, double angle = 0.0,
                     Color background = transparent);

/// Offset of the baseline start from the anchor point: (dx, dy) with y down.
void anchor_offset(const TextLayout& t, Anchor a, double& dx, double& dy);

}  // namespace switchyard::render::detail
