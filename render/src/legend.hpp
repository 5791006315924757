#pragma once
// Internal: a panel's legend: its entries (the labelled items, in order), its size, its drawing.

#include <cairo.h>

#include <string>
#include <vector>

#include <switchyard/render/figure.hpp>

#include "ink_map.hpp"

namespace switchyard::render::detail {

enum class SwatchKind { Area, Line, Arrow };

struct LegendEntry {
  Style style;
  SwatchKind kind = SwatchKind::Line;
  std::string label;
};

/// One entry per distinct (label, style) among the items; a box with an infinite bound gets
/// the note "(unbounded)".
std::vector<LegendEntry> legend_entries(const Axes& ax);
/// The legend's size in points (x = y = 0) with its entries in `columns` columns (row-major).
Rect legend_extent(cairo_t* cr, const Figure& fig, const std::vector<LegendEntry>& entries, int columns = 1);
/// Draw the legend into `where` (its size from legend_extent with the same columns).
void draw_legend(cairo_t* cr, const Figure& fig, const std::vector<LegendEntry>& entries, const Rect& where,
                 int columns = 1);

}  // namespace switchyard::render::detail
