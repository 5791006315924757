#include "figure_internal.hpp"
#include "text_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace switchyard::render {

Figure make_figure(int rows, int cols, double width_pt, double height_pt) {
  if (rows < 1 || cols < 1)
    throw std::invalid_argument(fmt::format("make_figure: expected rows, cols >= 1, got {} x {}", rows, cols));
  if (!(width_pt > 0.0) || !(height_pt > 0.0) || !std::isfinite(width_pt) || !std::isfinite(height_pt))
    throw std::invalid_argument(
        fmt::format("make_figure: expected a positive finite size, got {} x {} pt", width_pt, height_pt));
  Figure f;
  f.rows = rows;
  f.cols = cols;
  f.width = width_pt;
  f.height = height_pt;
  f.panels.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  return f;
}

Axes& Figure::at(int row, int col) {
  if (row < 0 || col < 0 || row >= rows || col >= cols ||
      static_cast<std::size_t>(row * cols + col) >= panels.size())
    throw std::out_of_range(fmt::format("Figure::at: panel ({}, {}) outside {} x {}", row, col, rows, cols));
  return panels[static_cast<std::size_t>(row * cols + col)];
}
const Axes& Figure::at(int row, int col) const { return const_cast<Figure&>(*this).at(row, col); }

Eigen::Vector2d PanelView::to_figure(const Eigen::Vector2d& p) const {
  return {area_x + (p.x() - xlim.lo) / (xlim.hi - xlim.lo) * area_w,
          area_y + (ylim.hi - p.y()) / (ylim.hi - ylim.lo) * area_h};
}

namespace {

// The smallest round step (1, 2, 2.5, 5 times a power of ten) that cuts the range into at
// most `target` intervals.
double nice_step(double range, int target) {
  const double n = std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(range / n)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (range / (m * mag) <= n + 1e-9) return m * mag;
  return 10.0 * mag;
}

}  // namespace

std::vector<double> ticks(Range r, int target_count) {
  if (!(r.hi > r.lo) || !std::isfinite(r.lo) || !std::isfinite(r.hi)) return {};
  // at most target_count intervals, but at least two ticks inside the range
  int n = std::max(1, target_count);
  double step = nice_step(r.hi - r.lo, n);
  double k0 = std::ceil(r.lo / step - 1e-9), k1 = std::floor(r.hi / step + 1e-9);
  while (k1 - k0 < 1.0 && n < 64) {
    step = nice_step(r.hi - r.lo, ++n);
    k0 = std::ceil(r.lo / step - 1e-9);
    k1 = std::floor(r.hi / step + 1e-9);
  }
  std::vector<double> out;
  for (double k = k0; k <= k1 && out.size() < 100; k += 1.0) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    out.push_back(v);
  }
  return out;
}

Range nice_range(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    throw std::invalid_argument(fmt::format("nice_range: expected finite lo <= hi, got [{}, {}]", lo, hi));
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) {
    const double d = std::max(0.5, 0.1 * std::abs(lo));
    lo -= d;
    hi += d;
  }
  const double step = nice_step(hi - lo, target_count);
  Range r{std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
  if (r.hi <= r.lo) r.hi = r.lo + step;
  return r;
}

namespace detail {

int tick_decimals(double step) {
  const double e = std::floor(std::log10(step) + 1e-9);
  const double m = step / std::pow(10.0, e);
  int d = std::max(0, static_cast<int>(-e));
  if (std::abs(m - 2.5) < 1e-6) d += 1;
  return std::min(d, 12);
}

std::string tick_label(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-') {
    bool zero = true;
    for (char c : s.substr(1))
      if (c != '0' && c != '.') zero = false;
    s = zero ? s.substr(1) : "\u2212" + s.substr(1);
  }
  return s;
}

void apply_dash(cairo_t* cr, Dash d, double width) {
  const double u = std::max(1.0, width);
  switch (d) {
    case Dash::Solid:
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      break;
    case Dash::Dashed: {
      const double p[] = {4.5 * u, 2.5 * u};
      cairo_set_dash(cr, p, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      break;
    }
    case Dash::Dotted: {
      const double p[] = {0.0, 2.2 * u};
      cairo_set_dash(cr, p, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      break;
    }
    case Dash::DashDot: {
      const double p[] = {5.0 * u, 2.0 * u, 0.0, 2.0 * u};
      cairo_set_dash(cr, p, 4, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      break;
    }
    case Dash::LongDash: {
      const double p[] = {9.0 * u, 3.5 * u};
      cairo_set_dash(cr, p, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      break;
    }
  }
}

void apply_line(cairo_t* cr, const Style& s) {
  cairo_set_source_rgba(cr, s.line.r, s.line.g, s.line.b, s.line.a);
  cairo_set_line_width(cr, s.line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  apply_dash(cr, s.dash, s.line_width);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Bounds {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  void add_x(double v) {
    if (std::isfinite(v)) { x0 = std::min(x0, v); x1 = std::max(x1, v); }
  }
  void add_y(double v) {
    if (std::isfinite(v)) { y0 = std::min(y0, v); y1 = std::max(y1, v); }
  }
  void add(const Eigen::Vector2d& p) {
    if (std::isfinite(p.x()) && std::isfinite(p.y())) { add_x(p.x()); add_y(p.y()); }
  }
};

Bounds data_bounds(const Axes& ax) {
  Bounds b;
  for (const Item& it : ax.items) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, PolygonItem> || std::is_same_v<T, CurveItem>) {
            for (const auto& p : v.points) b.add(p);
          } else if constexpr (std::is_same_v<T, EllipseItem>) {
            b.add(v.center - Eigen::Vector2d(v.rx, v.ry));
            b.add(v.center + Eigen::Vector2d(v.rx, v.ry));
          } else if constexpr (std::is_same_v<T, BoxItem>) {
            b.add_x(v.lo.x()); b.add_x(v.hi.x()); b.add_y(v.lo.y()); b.add_y(v.hi.y());
          } else if constexpr (std::is_same_v<T, ArrowItem>) {
            b.add(v.from); b.add(v.to);
          } else if constexpr (std::is_same_v<T, TextItem>) {
            b.add(v.at);
          }
        },
        it);
  }
  return b;
}

// Automatic limits: the data range widened to the next round tick values (a bound that is
// already a round value stays, so data may touch the frame there).
Range auto_range(double lo, double hi) {
  if (!(lo <= hi)) return Range{0.0, 1.0};
  return nice_range(lo, hi);
}

TextLayout measure(cairo_t* cr, const std::string& s, double size, const Figure& fig) {
  return layout_text(cr, s, size, fig.font_family);
}

constexpr double kTickLen = 3.5;
constexpr double kCapH = 0.73;

}  // namespace

namespace {

// Room kept free beside the plot area (for a legend outside it), points.
struct Reserve {
  double right = 0.0;
  double bottom = 0.0;
  double min_left = 0.0;  ///< at least this much room left of the plot area (column alignment)
};

// One panel laid out in its cell.
PanelGeom layout_panel(cairo_t* cr, const Figure& fig, std::size_t k, const Rect& cell, Reserve reserve) {
  const double fs = fig.font_size;
  const Axes& ax = fig.panels[k];
  PanelGeom g;
  g.cell_x = cell.x;
  g.cell_y = cell.y;
  g.cell_w = cell.w;
  g.cell_h = cell.h;
  double mt = 4.0, mb = 4.0 + reserve.bottom, ml = 4.0, mr = 6.0 + reserve.right;
  if (!ax.title.empty()) {
    const TextLayout t = measure(cr, ax.title, fs * 1.1, fig);
    mt += t.ascent + t.descent + 3.0;
  }
  if (!ax.scene) {
    const Bounds b = data_bounds(ax);
    g.x = ax.xlim ? *ax.xlim : auto_range(b.x0, b.x1);
    g.y = ax.ylim ? *ax.ylim : auto_range(b.y0, b.y1);
    if (!(g.x.hi > g.x.lo) || !(g.y.hi > g.y.lo))
      throw std::invalid_argument(fmt::format("figure panel {}: expected limits lo < hi, got x [{}, {}], y [{}, {}]",
                                              k, g.x.lo, g.x.hi, g.y.lo, g.y.hi));
    if (ax.frame) {
      // Margins from the widest tick labels of the y axis (before any aspect change; the
      // equal-aspect widening keeps the tick step or halves it, the labels stay similar).
      double wmax = 0.0;
      const auto yt = ticks(g.y);
      const int yd = yt.size() >= 2 ? tick_decimals(yt[1] - yt[0]) : 0;
      for (double v : yt) wmax = std::max(wmax, measure(cr, tick_label(v, yd), fs, fig).width);
      ml += kTickLen + 2.5 + wmax + fs * 0.3;
      if (!ax.ylabel.empty()) {
        const TextLayout t = measure(cr, ax.ylabel, fs * 1.05, fig);
        ml += t.ascent + t.descent + 3.0;
      }
      mb += kTickLen + 2.5 + fs * (kCapH + 0.3);
      if (!ax.xlabel.empty()) {
        const TextLayout t = measure(cr, ax.xlabel, fs * 1.05, fig);
        mb += t.ascent + t.descent + 3.0;
      }
      const auto xt = ticks(g.x);
      if (!xt.empty()) {
        const int xd = xt.size() >= 2 ? tick_decimals(xt[1] - xt[0]) : 0;
        const double wl = measure(cr, tick_label(xt.back(), xd), fs, fig).width;
        mr = std::max(mr, 0.5 * wl + 2.0);
      }
      mt = std::max(mt, 0.5 * fs + 2.0);
    }
  }
  if (ax.scene && !ax.scene->zlabel.empty()) {
    // The vertical axis's tick labels and title sit left of the scene's leftmost edge, which
    // the projection may put at the panel's left side: keep room for them in the cell.
    ml += measure(cr, ax.scene->zlabel, fs, fig).width + measure(cr, "-00", fs * 0.9, fig).width + 10.0;
  }
  ml = std::max(ml, reserve.min_left);
  g.ax = g.cell_x + ml;
  g.ay = g.cell_y + mt;
  g.aw = std::max(1.0, cell.w - ml - mr);
  g.ah = std::max(1.0, cell.h - mt - mb);
  if (!ax.scene && ax.equal_aspect) {
    const double sx = g.aw / (g.x.hi - g.x.lo);
    const double sy = g.ah / (g.y.hi - g.y.lo);
    if (sx > sy) {
      const double half = 0.5 * g.aw / sy, c = 0.5 * (g.x.lo + g.x.hi);
      g.x = Range{c - half, c + half};
    } else {
      const double half = 0.5 * g.ah / sx, c = 0.5 * (g.y.lo + g.y.hi);
      g.y = Range{c - half, c + half};
    }
  }
  if (!ax.scene) {
    g.xticks = ticks(g.x);
    g.yticks = ticks(g.y);
    g.xdec = g.xticks.size() >= 2 ? tick_decimals(g.xticks[1] - g.xticks[0]) : 0;
    g.ydec = g.yticks.size() >= 2 ? tick_decimals(g.yticks[1] - g.yticks[0]) : 0;
  }
  return g;
}

constexpr double kLegendMargin = 5.0;  // points between a legend and the plot area's frame

// Where a panel's legend goes, decided on the panel laid out without reserves.
struct LegendPlan {
  enum Kind { Hidden, Inside, Right, Below } kind = Hidden;
  int spot = 0;     // Inside: index into inside_spot's eight places
  int columns = 1;  // Below: entries per row
  Rect size;        // the legend's extent
};

// The eight places inside the plot area: the corners, then the edges' middles.
Rect inside_spot(const PanelGeom& p, const Rect& size, int spot) {
  const double m = kLegendMargin;
  const double left = p.ax + m, right = p.ax + p.aw - m - size.w;
  const double top = p.ay + m, bottom = p.ay + p.ah - m - size.h;
  const double mid_x = p.ax + 0.5 * (p.aw - size.w), mid_y = p.ay + 0.5 * (p.ah - size.h);
  const double xs[8] = {right, left, left, right, mid_x, mid_x, left, right};
  const double ys[8] = {top, top, bottom, bottom, top, bottom, mid_y, mid_y};
  return Rect{xs[spot], ys[spot], size.w, size.h};
}

// At the corner asked for; for Best, the inside place that covers no data and no text; else
// outside the plot area: right of it, or below it in as many columns as fit, whichever keeps
// 60 % of the plot area's width and height; else the inside place with the least ink.
LegendPlan plan_legend(cairo_t* cr, const Figure& fig, std::size_t k, const Rect& cell, const PanelGeom& g) {
  const Axes& ax = fig.panels[k];
  LegendPlan plan;
  if (g.legend.empty() || ax.legend == LegendPosition::None || ax.scene) return plan;
  plan.size = legend_extent(cr, fig, g.legend);
  plan.kind = LegendPlan::Inside;
  switch (ax.legend) {
    case LegendPosition::UpperRight: plan.spot = 0; return plan;
    case LegendPosition::UpperLeft: plan.spot = 1; return plan;
    case LegendPosition::LowerLeft: plan.spot = 2; return plan;
    case LegendPosition::LowerRight: plan.spot = 3; return plan;
    default: break;
  }
  const InkMap ink = ink_map(fig, ax, g);
  const std::vector<LabelRequest> texts = text_requests(cr, fig, ax, g);
  double best = std::numeric_limits<double>::infinity();
  for (int spot = 0; spot < 8; ++spot) {
    const Rect r = inside_spot(g, plan.size, spot);
    double cost = ink.ink(r);
    for (const LabelRequest& t : texts)
      if (r.overlaps(t.box)) cost += t.box.w * t.box.h;
    if (cost < best) {
      best = cost;
      plan.spot = spot;
    }
  }
  // Anti-aliased edges next to the box leave a few pixels' worth of coverage.
  const double free_ink = 2.0;
  if (best <= free_ink && ax.legend == LegendPosition::Best) return plan;
  const auto keeps_room = [&](const PanelGeom& p) {
    return ax.legend == LegendPosition::Outside || (p.aw >= 0.6 * g.aw && p.ah >= 0.6 * g.ah);
  };
  const PanelGeom right = layout_panel(cr, fig, k, cell, Reserve{plan.size.w + 2.0 * kLegendMargin, 0.0});
  if (keeps_room(right) && right.aw >= plan.size.w) {
    plan.kind = LegendPlan::Right;
    return plan;
  }
  int columns = static_cast<int>(g.legend.size());
  Rect wide = legend_extent(cr, fig, g.legend, columns);
  while (columns > 1 && wide.w > g.aw) wide = legend_extent(cr, fig, g.legend, --columns);
  const PanelGeom below = layout_panel(cr, fig, k, cell, Reserve{0.0, wide.h + kLegendMargin});
  if (keeps_room(below) && wide.w <= cell.w) {
    plan.kind = LegendPlan::Below;
    plan.columns = columns;
    plan.size = wide;
  }
  return plan;
}

}  // namespace

// Panels are laid out twice: the plot areas of a column share their left edge, and the room
// that a legend outside its plot area needs is kept in every panel of its column (right) or
// row (below), so that the panels stay aligned.
std::vector<PanelGeom> layout_figure(cairo_t* cr, const Figure& fig) {
  const double fs = fig.font_size;
  const double pad = 4.0;
  double top = pad;
  if (!fig.title.empty()) {
    const TextLayout t = measure(cr, fig.title, fs * 1.25, fig);
    top += t.ascent + t.descent + 4.0;
  }
  const double cw = (fig.width - 2 * pad) / fig.cols;
  const double ch = (fig.height - top - pad) / fig.rows;
  const auto cell_of = [&](std::size_t k) {
    const int row = static_cast<int>(k) / fig.cols, col = static_cast<int>(k) % fig.cols;
    return Rect{pad + col * cw, top + row * ch, cw, ch};
  };
  std::vector<PanelGeom> out;
  std::vector<LegendPlan> plans;
  std::vector<double> right(static_cast<std::size_t>(fig.cols), 0.0), below(static_cast<std::size_t>(fig.rows), 0.0);
  std::vector<double> left(static_cast<std::size_t>(fig.cols), 0.0);
  for (std::size_t k = 0; k < fig.panels.size(); ++k) {
    PanelGeom g = layout_panel(cr, fig, k, cell_of(k), Reserve{});
    g.legend = legend_entries(fig.panels[k]);
    plans.push_back(plan_legend(cr, fig, k, cell_of(k), g));
    const LegendPlan& p = plans.back();
    const auto col = k % static_cast<std::size_t>(fig.cols), row = k / static_cast<std::size_t>(fig.cols);
    if (p.kind == LegendPlan::Right) right[col] = std::max(right[col], p.size.w + 2.0 * kLegendMargin);
    if (p.kind == LegendPlan::Below) below[row] = std::max(below[row], p.size.h + kLegendMargin);
    if (!fig.panels[k].scene) left[col] = std::max(left[col], g.ax - g.cell_x);
    out.push_back(std::move(g));
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto col = k % static_cast<std::size_t>(fig.cols), row = k / static_cast<std::size_t>(fig.cols);
    const Rect cell = cell_of(k);
    if (right[col] > 0.0 || below[row] > 0.0 || (!fig.panels[k].scene && out[k].ax - out[k].cell_x < left[col])) {
      std::vector<LegendEntry> entries = std::move(out[k].legend);
      out[k] = layout_panel(cr, fig, k, cell, Reserve{right[col], below[row], left[col]});
      out[k].legend = std::move(entries);
    }
    PanelGeom& g = out[k];
    const LegendPlan& p = plans[k];
    switch (p.kind) {
      case LegendPlan::Hidden: break;
      case LegendPlan::Inside: g.legend_box = inside_spot(g, p.size, p.spot); break;
      case LegendPlan::Right: g.legend_box = Rect{g.ax + g.aw + kLegendMargin, g.ay, p.size.w, p.size.h}; break;
      case LegendPlan::Below:
        g.legend_box = Rect{g.ax + 0.5 * (g.aw - p.size.w), cell.bottom() - p.size.h - 2.0, p.size.w, p.size.h};
        g.legend_columns = p.columns;
        break;
    }
    if (!fig.panels[k].scene) g.ink = ink_map(fig, fig.panels[k], g);
  }
  return out;
}

}  // namespace detail

PanelView panel_view(const Figure& fig, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= fig.panels.size())
    throw std::out_of_range(fmt::format("panel_view: panel {} of {}", index, fig.panels.size()));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(s);
  std::vector<detail::PanelGeom> g;
  try {
    g = detail::layout_figure(cr, fig);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    throw;
  }
  cairo_destroy(cr);
  cairo_surface_destroy(s);
  const detail::PanelGeom& p = g[static_cast<std::size_t>(index)];
  return PanelView{p.ax, p.ay, p.aw, p.ah, p.x, p.y};
}

}  // namespace switchyard::render
