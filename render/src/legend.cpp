#include "legend.hpp"

#include "figure_internal.hpp"
#include "primitives.hpp"
#include "text_layout.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

namespace switchyard::render::detail {
namespace {

constexpr double kSwatch = 20.0, kGap = 5.0, kPad = 4.5, kRowGap = 2.5;

double font_size(const Figure& fig) { return fig.font_size * 0.95; }

double row_height(const TextLayout& t, double fs) { return std::max(t.ascent + t.descent, fs * 0.95); }

bool is_unbounded(const BoxItem& b) {
  return std::isinf(b.lo.x()) || std::isinf(b.hi.x()) || std::isinf(b.lo.y()) || std::isinf(b.hi.y());
}

}  // namespace

std::vector<LegendEntry> legend_entries(const Axes& ax) {
  std::vector<LegendEntry> out;
  const auto add = [&](const Style& s, SwatchKind k, std::string label) {
    if (label.empty()) return;
    for (const LegendEntry& e : out)
      if (e.label == label && e.style == s) return;
    out.push_back(LegendEntry{s, k, std::move(label)});
  };
  for (const Item& it : ax.items) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, PolygonItem> || std::is_same_v<T, EllipseItem>) {
            add(v.style, SwatchKind::Area, v.style.label);
          } else if constexpr (std::is_same_v<T, BoxItem>) {
            if (!v.style.label.empty())
              add(v.style, SwatchKind::Area, is_unbounded(v) ? v.style.label + " (unbounded)" : v.style.label);
          } else if constexpr (std::is_same_v<T, CurveItem>) {
            add(v.style, SwatchKind::Line, v.style.label);
          } else if constexpr (std::is_same_v<T, ArrowItem>) {
            add(v.style, SwatchKind::Arrow, v.style.label);
          }
        },
        it);
  }
  return out;
}

namespace {

// Column widths (text only) and row heights of the grid of entries.
struct Grid {
  std::vector<double> col_w, row_h;
};

Grid grid_of(cairo_t* cr, const Figure& fig, const std::vector<LegendEntry>& entries, int columns) {
  const double fs = font_size(fig);
  const auto cols = static_cast<std::size_t>(std::max(1, columns));
  Grid g;
  g.col_w.assign(cols, 0.0);
  g.row_h.assign((entries.size() + cols - 1) / cols, 0.0);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const TextLayout t = layout_text(cr, entries[i].label, fs, fig.font_family);
    g.col_w[i % cols] = std::max(g.col_w[i % cols], t.width);
    g.row_h[i / cols] = std::max(g.row_h[i / cols], row_height(t, fs));
  }
  return g;
}

constexpr double kColumnGap = 10.0;

}  // namespace

Rect legend_extent(cairo_t* cr, const Figure& fig, const std::vector<LegendEntry>& entries, int columns) {
  const Grid g = grid_of(cr, fig, entries, columns);
  double w = 2 * kPad - kColumnGap, h = 2 * kPad - kRowGap;
  for (double cw : g.col_w) w += kSwatch + kGap + cw + kColumnGap;
  for (double rh : g.row_h) h += rh + kRowGap;
  return Rect{0.0, 0.0, w, h};
}

void draw_legend(cairo_t* cr, const Figure& fig, const std::vector<LegendEntry>& entries, const Rect& where,
                 int columns) {
  const double fs = font_size(fig);
  const Grid g = grid_of(cr, fig, entries, columns);
  cairo_rectangle(cr, where.x, where.y, where.w, where.h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 1.0);
  cairo_set_line_width(cr, 0.5);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  const std::size_t cols = g.col_w.size();
  double y = where.y + kPad;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const TextLayout t = layout_text(cr, e.label, fs, fig.font_family);
    const double rh = g.row_h[i / cols];
    const double cy = y + 0.5 * rh;
    double sx = where.x + kPad;
    for (std::size_t c = 0; c < i % cols; ++c) sx += kSwatch + kGap + g.col_w[c] + kColumnGap;
    switch (e.kind) {
      case SwatchKind::Area:
        cairo_rectangle(cr, sx + 1, cy - 0.3 * rh, kSwatch - 2, 0.6 * rh);
        fill_and_stroke(cr, e.style);
        break;
      case SwatchKind::Line:
        if (draws_line(e.style)) {
          cairo_move_to(cr, sx, cy);
          cairo_line_to(cr, sx + kSwatch, cy);
          apply_line(cr, e.style);
          cairo_stroke(cr);
        }
        draw_marker(cr, e.style, sx + 0.5 * kSwatch, cy);
        break;
      case SwatchKind::Arrow:
        draw_arrow_dev(cr, e.style, sx, cy, sx + kSwatch, cy, 5.0);
        break;
    }
    // baseline so that the text's box is centred on the row
    draw_layout(cr, t, sx + kSwatch + kGap, cy + 0.5 * (t.ascent - t.descent), black, fig.font_family);
    if (i % cols == cols - 1) y += rh + kRowGap;
  }
}

}  // namespace switchyard::render::detail
