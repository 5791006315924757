#pragma once
// Line, fill and marker style of one drawn item, and the default styles for series and sets.

#include <string>

#include <switchyard/render/color.hpp>

namespace switchyard::render {

enum class Dash { Solid, Dashed, Dotted, DashDot, LongDash };
enum class Marker { None, Circle, Square, Triangle, Diamond, Cross, Plus };

/// How an item is drawn. A zero alpha means "not drawn": a fill with fill.a == 0 leaves the
/// inside empty, a line with line.a == 0 (or line_width == 0) leaves out the outline.
/// A non-empty `label` adds a legend entry to the panel.
struct Style {
  Color line = black;
  Color fill = transparent;
  double line_width = 1.0;   ///< points
  Dash dash = Dash::Solid;
  Marker marker = Marker::None;
  double marker_size = 4.0;  ///< points (diameter)
  bool marker_filled = true; ///< filled with the line colour, else filled white
  int marker_every = 0;      ///< draw a marker every n points; 0 = about 12 markers per curve
  std::string label;         ///< legend text (markup, see text.hpp); empty = no entry

  friend bool operator==(const Style&, const Style&) = default;
};

/// The i-th series style: palette(i), a dash pattern and a marker that both vary with i,
/// so that curves stay distinct in greyscale. `label` is copied into the style.
Style series_style(int i, std::string label = {});
/// The i-th set style: a translucent fill (alpha 0.25) with an opaque outline of the same
/// colour, the dash of series_style(i).
Style set_style(int i, std::string label = {});

// Small builders that return a modified copy, e.g. with_dash(series_style(0, "x"), Dash::Dotted).
Style with_label(Style s, std::string label);
Style with_dash(Style s, Dash d);
Style with_marker(Style s, Marker m);
Style with_line_width(Style s, double w);

}  // namespace switchyard::render
