// One builder per paper figure. Every set drawn is the projection of a computed set (the modes'
// initial sets, their reach tubes); every curve a computed trajectory of the nonlinear plant.
#include <switchyard/figures/paper_data.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include <switchyard/helicopter/parameters.hpp>
#include <switchyard/render/color.hpp>
#include <switchyard/render/draw.hpp>
#include <switchyard/render/draw_sets.hpp>
#include <switchyard/render/scene3d.hpp>
#include <switchyard/render/text.hpp>

namespace switchyard::figures {

namespace r = switchyard::render;
using Eigen::Vector2d;
using Eigen::Vector3d;
using helicopter::PX;
using helicopter::PZ;
using helicopter::THETA;
using helicopter::THRUST;
using helicopter::TILT;
using helicopter::VX;
using helicopter::VZ;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Fixed styles: S_k keeps its style in every figure; tubes are grey outlines.
r::Style s_style(int k, std::string label) { return r::set_style(k - 1, std::move(label)); }

r::Style tube_style(std::string label, double fill_alpha = 0.0) {
  r::Style s;
  s.line = r::rgb(0x333333);
  s.fill = r::with_alpha(r::rgb(0x555555), fill_alpha);
  s.line_width = 0.8;
  s.label = std::move(label);
  return s;
}

r::Style flow_style(std::string label) {
  r::Style s;
  s.line = r::rgb(0x777777);
  s.line_width = 0.6;
  s.label = std::move(label);
  return s;
}

void draw_projected(r::Axes& ax, const Projected& p, const r::Style& style) {
  std::visit([&](const auto& s) { r::draw_set(ax, s, style, {0, 1}); }, p);
}

// A zonotope over the tracked coordinates of a mode projected onto two state coordinates.
Zonotope project_tracked(const reach::SetpointMode& mode, const Zonotope& z, Eigen::Index a, Eigen::Index b) {
  const auto ia = tracked_position(mode, a);
  const auto ib = tracked_position(mode, b);
  if (!ia || !ib) throw std::invalid_argument("project_tracked: coordinate not tracked by the mode");
  return project(z, std::vector<Eigen::Index>{*ia, *ib});
}

std::string seconds(double t) { return fmt::format("{:.1f} s", t); }

// When the tube of a switch is inside the next initial set: reach's proven t* when the switch
// is proven consistent, else the first tube sample inside S_j (sets' containment), else none.
struct EntryTime {
  double t = 0.0;
  bool proven = false;  ///< reach::consistent_switch said Consistent
  bool inside = false;  ///< some tube sample is inside S_j
  std::string label() const {
    if (proven) return fmt::format("t* = {:.1f} s", t);
    if (inside) return fmt::format("t = {:.1f} s", t);
    return fmt::format("t = {:.1f} s (not inside)", t);
  }
};

EntryTime entry_time(const reach::ConsistencyResult& c, const std::optional<std::size_t>& inside,
                     const reach::ModeTube& tube) {
  if (c.verdict == reach::Consistency::Consistent) return {c.entry_upper, true, true};
  if (inside) return {tube.times[*inside], false, true};
  return {std::min(tube.times.back(), 20.0), false, false};
}

// The note on a panel that says what the drawn tube is.
std::string tube_note(const PaperData& d, const reach::ConsistencyResult& c) {
  std::string s = c.verdict == reach::Consistency::Consistent ? "switch proven consistent (reach)"
                                                              : "reach verdict: not proven";
  if (!d.linearised.empty()) s += "; tube of the linearised loop";
  return s;
}

// Sample times 0 = s_0 < ... < s_{n-1} = t*, rounded to tube samples.
std::vector<std::size_t> samples_until(const reach::ModeTube& tube, double t_star, int n) {
  std::vector<std::size_t> out;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = sample_at(tube, t_star * i / (n - 1));
    if (out.empty() || out.back() != k) out.push_back(k);
  }
  return out;
}

// The band [lo(t), hi(t)] of one state coordinate over the tube's segments on [0, t_end], for
// reference r, as a polygon in the (t, x) plane (sound over each segment).
std::vector<Vector2d> tube_band(const reach::SetpointMode& mode, const reach::ModeTube& tube, const Eigen::VectorXd& ref,
                                Eigen::Index state, double t_end) {
  const auto pos = tracked_position(mode, state);
  if (!pos) throw std::invalid_argument("tube_band: coordinate not tracked");
  // Segments are merged in groups (max / min over the group: still an enclosure) so that the
  // polygon has at most ~300 steps and the vector files stay small.
  std::size_t count = 0;
  while (count + 1 < tube.size() && tube.times[count] < t_end) ++count;
  const std::size_t group = std::max<std::size_t>(1, (count + 299) / 300);
  std::vector<Vector2d> upper, lower;
  for (std::size_t k0 = 0; k0 < count; k0 += group) {
    const std::size_t k1 = std::min(count, k0 + group);
    double lo = kInf, hi = -kInf;
    for (std::size_t k = k0; k < k1; ++k) {
      const auto rg = coordinate_range(reach::segment_set_at(tube, k, ref), *pos);
      lo = std::min(lo, rg[0]);
      hi = std::max(hi, rg[1]);
    }
    upper.emplace_back(tube.times[k0], hi);
    upper.emplace_back(tube.times[k1], hi);
    lower.emplace_back(tube.times[k0], lo);
    lower.emplace_back(tube.times[k1], lo);
  }
  std::vector<Vector2d> poly = upper;
  poly.insert(poly.end(), lower.rbegin(), lower.rend());
  return poly;
}

// Limits that show the whole band and at least [lo, hi] (capped at +-100 for exploding tubes).
r::Range band_range(const std::vector<Vector2d>& band, double lo, double hi) {
  for (const auto& p : band) {
    lo = std::min(lo, std::max(p(1), -100.0));
    hi = std::max(hi, std::min(p(1), 100.0));
  }
  return r::nice_range(lo, hi, 6);
}

// A vertical marker line at t = x over the panel's y range.
void vline(r::Axes& ax, double x, double y0, double y1, const r::Style& s) {
  r::plot_curve(ax, std::vector<double>{x, x}, std::vector<double>{y0, y1}, s);
}

r::Style marker_line(std::string label = {}) {
  r::Style s;
  s.line = r::rgb(0x000000);
  s.line_width = 0.7;
  s.dash = r::Dash::Dotted;
  s.label = std::move(label);
  return s;
}

// The run's samples of stage `stage` (every `every`-th sample, plus the last of the stage).
std::vector<std::size_t> stage_samples(const helicopter::NonlinearRun& run, std::size_t stage, std::size_t every) {
  std::vector<std::size_t> idx;
  const auto& res = run.result;
  std::size_t count = 0;
  std::size_t last = res.states.size();
  for (std::size_t i = 0; i < res.states.size(); ++i) {
    if (res.stage_of_sample[i] != stage) continue;
    if (count++ % every == 0) idx.push_back(i);
    last = i;
  }
  if (last < res.states.size() && (idx.empty() || idx.back() != last)) idx.push_back(last);
  return idx;
}

std::vector<Vector2d> run_curve(const helicopter::NonlinearRun& run, Eigen::Index a, Eigen::Index b, std::size_t every,
                                std::optional<std::size_t> stage = std::nullopt) {
  std::vector<Vector2d> pts;
  const auto& res = run.result;
  if (stage) {
    for (std::size_t i : stage_samples(run, *stage, every)) pts.emplace_back(res.states[i](a), res.states[i](b));
    return pts;
  }
  for (std::size_t i = 0; i < res.states.size(); i += every) pts.emplace_back(res.states[i](a), res.states[i](b));
  if (!res.states.empty()) pts.emplace_back(res.states.back()(a), res.states.back()(b));
  return pts;
}

const char* kModeNames[4] = {"hover", "cruise", "ascend", "descend"};

}  // namespace

// --- Fig. 1 --------------------------------------------------------------------------------

r::Figure figure1(const PaperData& d) {
  const auto& hover = d.modes[0];
  const auto& cruise = d.modes[1];
  const EntryTime et = entry_time(d.c12, d.inside12, hover.tube);
  const double t_star = et.t;
  r::Figure fig = r::make_figure(1, 1, 400, 330);
  fig.title = "Fig. 1: consistent mode switching, S_1(r_1) \u2286 Pre_1(S_2(r_2), r_1)";
  r::Axes& ax = fig.at(0, 0);
  ax.xlabel = "p_x [m]";
  ax.ylabel = "\\dot{p}_x [m/s]";
  ax.grid = true;
  ax.equal_aspect = true;
  ax.xlim = r::Range{-6, 6};
  ax.ylim = r::Range{-5, 5};
  draw_projected(ax, project_product(initial_set(cruise.mode, d.r2), {PX, VX}), s_style(2, "S_j = S_2(r_2)"));
  draw_projected(ax, project_product(initial_set(hover.mode, d.r1), {PX, VX}), s_style(1, "S_i = S_1(r_1)"));
  bool first = true;
  for (const auto& run : d.hover_flows) {
    r::plot_curve(ax, run_curve(run, PX, VX, 5),
                  flow_style(first ? "\\phi_1(t, r_1, x_0), x_0 \u2208 \u2202S_1" : ""));
    first = false;
  }
  const auto ks = samples_until(hover.tube, t_star, 4);
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const bool last = i + 1 == ks.size();
    const Zonotope z = project_tracked(hover.mode, reach::state_set_at(hover.tube, ks[i], d.r1), PX, VX);
    r::Style st = tube_style(i == 1 ? "reach tube of q_1 at t_k" : "");
    if (last) {
      st = tube_style(fmt::format("tube at {}{}", et.label(), et.inside ? ": inside S_2" : ""), 0.45);
      st.line_width = 1.4;
    }
    if (i == 0) continue;  // t = 0 is the outer polygon of S_1 itself
    r::draw_set(ax, z, st, {0, 1});
    const auto rx = coordinate_range(z, 0);
    const auto ry = coordinate_range(z, 1);
    r::text(ax, Vector2d(rx[1], 0.5 * (ry[0] + ry[1])), fmt::format(" t = {}", seconds(hover.tube.times[ks[i]])),
            r::Anchor::Left, 7.0);
  }
  r::text(ax, Vector2d(-5.8, 4.6), "S_1(r_1) \u2284 S_2(r_2) at t = 0", r::Anchor::Left, 7.5);
  r::text(ax, Vector2d(-5.8, -4.6), tube_note(d, d.c12), r::Anchor::Left, 6.5);
  return fig;
}

// --- Fig. 3 --------------------------------------------------------------------------------

r::Figure figure3(const PaperData& d) {
  r::Figure fig = r::make_figure(1, 1, 420, 340);
  fig.title = "Fig. 3: feasible trajectories q_1 \u2192 q_2 \u2192 q_3 (nonlinear plant)";
  r::Axes& ax = fig.at(0, 0);
  ax.xlabel = "\\dot{p}_x [m/s]";
  ax.ylabel = "\\dot{p}_z [m/s]  (z down)";
  ax.grid = true;
  ax.equal_aspect = true;
  ax.xlim = r::Range{-5, 9};
  ax.ylim = r::Range{-5, 5};
  draw_projected(ax, project_product(initial_set(d.modes[0].mode, d.r1), {VX, VZ}), s_style(1, "S_1(r_1)"));
  draw_projected(ax, project_product(initial_set(d.modes[1].mode, d.r2), {VX, VZ}), s_style(2, "S_2(r_2)"));
  draw_projected(ax, project_product(initial_set(d.modes[2].mode, d.r3), {VX, VZ}), s_style(3, "S_3(r_3)"));
  // Trajectories: one line per stage (solid hover, dashed cruise, dotted ascend).
  const r::Dash dashes[3] = {r::Dash::Solid, r::Dash::Dashed, r::Dash::Solid};
  const double widths[3] = {0.9, 0.9, 1.5};
  std::vector<const helicopter::NonlinearRun*> runs{&d.run};
  for (const auto& f : d.fan) runs.push_back(&f);
  std::vector<Vector2d> sw1, sw2, starts;
  bool labelled[3] = {false, false, false};
  for (std::size_t ri = 0; ri < runs.size(); ++ri) {
    const auto& run = *runs[ri];
    for (std::size_t s = 0; s < 3; ++s) {
      const auto pts = run_curve(run, VX, VZ, 2, s);
      if (pts.size() < 2) continue;
      r::Style st;
      st.line = s == 0 ? r::rgb(0x000000) : (s == 1 ? r::rgb(0x444444) : r::rgb(0x000000));
      st.dash = dashes[s];
      st.line_width = widths[s];
      if (!labelled[s]) st.label = fmt::format("in {} ({})", mode_markup(s), kModeNames[s]);
      labelled[s] = true;
      r::plot_curve(ax, pts, st);
    }
    starts.emplace_back(run.result.states.front()(VX), run.result.states.front()(VZ));
    if (run.result.switch_states.size() > 0) sw1.emplace_back(run.result.switch_states[0](VX), run.result.switch_states[0](VZ));
    if (run.result.switch_states.size() > 1) sw2.emplace_back(run.result.switch_states[1](VX), run.result.switch_states[1](VZ));
  }
  r::Style m0;
  m0.marker = r::Marker::Circle;
  m0.marker_filled = false;
  m0.marker_size = 5;
  m0.label = "x_0 \u2208 S_1(r_1) \u00d7 S_{in}";
  r::scatter(ax, starts, m0);
  r::Style m1;
  m1.marker = r::Marker::Square;
  m1.marker_size = 5;
  m1.line = r::rgb(0x000000);
  m1.label = "switch q_1 \u2192 q_2";
  if (!sw1.empty()) r::scatter(ax, sw1, m1);
  r::Style m2 = m1;
  m2.marker = r::Marker::Triangle;
  m2.marker_size = 6;
  m2.label = "switch q_2 \u2192 q_3";
  if (!sw2.empty()) r::scatter(ax, sw2, m2);
  r::Style mr;
  mr.marker = r::Marker::Plus;
  mr.marker_size = 7;
  mr.line_width = 1.2;
  r::scatter(ax, {Vector2d(d.r2(0), d.r2(1)), Vector2d(d.r3(0), d.r3(1))}, mr);
  r::text(ax, Vector2d(d.r2(0), d.r2(1)), "r_2", r::Anchor::TopLeft, 8.0, r::black);
  r::text(ax, Vector2d(d.r3(0), d.r3(1)), "r_3", r::Anchor::TopLeft, 8.0, r::black);
  return fig;
}

// --- Fig. 4 --------------------------------------------------------------------------------

r::Figure figure4(const PaperData& d) {
  r::Figure fig = r::make_figure(1, 2, 560, 270);
  fig.title = "Fig. 4: initial sets S_1(r_1) (r_1 = 0), S_2, S_3, S_4 projected";
  const Eigen::VectorXd refs[4] = {d.r1, d.r2, d.r3, Eigen::Vector2d(3.0, 1.0)};
  for (int panel = 0; panel < 2; ++panel) {
    const Eigen::Index p = panel == 0 ? PX : PZ;
    const Eigen::Index v = panel == 0 ? VX : VZ;
    r::Axes& ax = fig.at(0, panel);
    ax.title = panel == 0 ? "(a) p_x\u2013\\dot{p}_x plane" : "(b) p_z\u2013\\dot{p}_z plane (z down)";
    ax.xlabel = panel == 0 ? "p_x [m]" : "p_z [m]";
    ax.ylabel = panel == 0 ? "\\dot{p}_x [m/s]" : "\\dot{p}_z [m/s]";
    ax.grid = true;
    ax.xlim = r::Range{-6, 6};
    ax.ylim = r::Range{-6, 6};
    std::vector<Projected> proj;
    for (int k = 0; k < 4; ++k) proj.push_back(project_product(initial_set(d.modes[static_cast<std::size_t>(k)].mode, refs[k]), {p, v}));
    // Projections that coincide (S_3 and S_4 on the p_x plane) are drawn once, labelled with both.
    std::vector<bool> drawn(4, false);
    for (int k = 3; k >= 0; --k) {
      if (drawn[static_cast<std::size_t>(k)]) continue;
      std::string label = fmt::format("S_{}", k + 1);
      for (int j = k - 1; j >= 1; --j) {
        const Box* a = std::get_if<Box>(&proj[static_cast<std::size_t>(k)]);
        const Box* b = std::get_if<Box>(&proj[static_cast<std::size_t>(j)]);
        if (a != nullptr && b != nullptr && a->lower() == b->lower() && a->upper() == b->upper()) {
          label = fmt::format("S_{} = S_{}", j + 1, k + 1);
          drawn[static_cast<std::size_t>(j)] = true;
        }
      }
      if (k == 0) label = "S_1(r_1)";
      draw_projected(ax, proj[static_cast<std::size_t>(k)], s_style(k + 1, label));
    }
  }
  return fig;
}

// --- Fig. 5 --------------------------------------------------------------------------------

r::Figure figure5a(const PaperData& d) {
  const auto& hover = d.modes[0];
  const auto& cruise = d.modes[1];
  const EntryTime et = entry_time(d.c12, d.inside12, hover.tube);
  const double t_star = et.t;
  r::Figure fig = r::make_figure(1, 2, 600, 280);
  fig.title = fmt::format("Fig. 5(a): reachability for q_1 \u2192 q_2 (r_1 = [{:g}, {:g}], r_2 = [{:g}, {:g}])", d.r1(0),
                          d.r1(1), d.r2(0), d.r2(1));
  r::Axes& ax = fig.at(0, 0);
  ax.title = "p_x\u2013\\dot{p}_x plane";
  ax.xlabel = "p_x [m]";
  ax.ylabel = "\\dot{p}_x [m/s]";
  ax.grid = true;
  ax.equal_aspect = true;
  ax.xlim = r::Range{-6, 6};
  ax.ylim = r::Range{-5, 5};
  draw_projected(ax, project_product(initial_set(cruise.mode, d.r2), {PX, VX}), s_style(2, "S_2(r_2)"));
  draw_projected(ax, project_product(initial_set(hover.mode, d.r1), {PX, VX}), s_style(1, "S_1(r_1)"));
  const auto ks = samples_until(hover.tube, t_star, 6);
  for (std::size_t i = 1; i < ks.size(); ++i) {
    const bool last = i + 1 == ks.size();
    const Zonotope z = project_tracked(hover.mode, reach::state_set_at(hover.tube, ks[i], d.r1), PX, VX);
    r::Style st = tube_style(i == 1 ? "tube of q_1 at t_k" : "");
    if (last) {
      st = tube_style(fmt::format("tube at {}", et.label()), 0.45);
      st.line_width = 1.4;
    }
    r::draw_set(ax, z, st, {0, 1});
    const auto ry = coordinate_range(z, 1);
    const auto rx = coordinate_range(z, 0);
    if (!last || i % 2 == 1)
      r::text(ax, Vector2d(0.5 * (rx[0] + rx[1]), ry[1]), seconds(hover.tube.times[ks[i]]), r::Anchor::Bottom, 6.5);
  }

  r::Axes& bx = fig.at(0, 1);
  bx.title = "\\dot{p}_x of the tube over time";
  bx.xlabel = "t [s]";
  bx.ylabel = "\\dot{p}_x [m/s]";
  bx.grid = true;
  const double t_end = std::min(hover.tube.times.back(), std::max(2.0 * t_star, 5.0));
  bx.xlim = r::Range{0, t_end};
  const auto band = tube_band(hover.mode, hover.tube, d.r1, VX, t_end);
  const r::Range yr = band_range(band, -5, 5);
  bx.ylim = yr;
  const Box s2 = std::get<Box>(project_product(initial_set(cruise.mode, d.r2), {PX, VX}));
  r::draw_box(bx, Vector2d(-kInf, s2.lower()(1)), Vector2d(kInf, s2.upper()(1)), s_style(2, "S_2(r_2)"));
  r::fill_polygon(bx, band, tube_style("tube of q_1", 0.3));
  vline(bx, t_star, yr.lo, yr.hi, marker_line(et.label()));
  r::text(bx, Vector2d(t_end, yr.lo), tube_note(d, d.c12) + " ", r::Anchor::BottomRight, 6.5);
  return fig;
}

r::Figure figure5b(const PaperData& d) {
  const auto& cruise = d.modes[1];
  const auto& ascend = d.modes[2];
  const EntryTime et = entry_time(d.c23, d.inside23, cruise.tube);
  const double t_star = et.t;
  r::Figure fig = r::make_figure(1, 3, 720, 260);
  fig.title = fmt::format("Fig. 5(b): reachability for q_2 \u2192 q_3 (r_2 = [{:g}, {:g}], r_3 = [{:g}, {:g}]); "
                          "p_x is free in cruise: the tube bounds only velocities",
                          d.r2(0), d.r2(1), d.r3(0), d.r3(1));
  const Box s2x = std::get<Box>(project_product(initial_set(cruise.mode, d.r2), {PX, VX}));
  const Box s3x = std::get<Box>(project_product(initial_set(ascend.mode, d.r3), {PX, VX}));
  const Box s3z = std::get<Box>(project_product(initial_set(ascend.mode, d.r3), {PZ, VZ}));
  const Box s2z = std::get<Box>(project_product(initial_set(cruise.mode, d.r2), {PZ, VZ}));

  r::Axes& ax = fig.at(0, 0);
  ax.title = "p_x\u2013\\dot{p}_x plane";
  ax.xlabel = "p_x [m]";
  ax.ylabel = "\\dot{p}_x [m/s]";
  ax.grid = true;
  ax.xlim = r::Range{-6, 6};
  ax.ylim = r::Range{-5, 6};
  r::draw_set(ax, s2x, s_style(2, "S_2(r_2)"));
  r::draw_set(ax, s3x, s_style(3, "S_3(r_3)"));
  // The tube's \dot p_x extent at t*, a band over every p_x.
  const auto vx_pos = tracked_position(cruise.mode, VX);
  if (!vx_pos) throw std::runtime_error("figure5b: cruise does not track v_x");
  const std::size_t ks = sample_at(cruise.tube, t_star);
  const auto rg = coordinate_range(reach::state_set_at(cruise.tube, ks, d.r2), *vx_pos);
  r::Style st = tube_style(fmt::format("tube at {}", et.label()), 0.45);
  st.line_width = 1.4;
  r::draw_box(ax, Vector2d(-kInf, rg[0]), Vector2d(kInf, rg[1]), st);

  const double t_end = std::min(cruise.tube.times.back(), std::max(1.6 * t_star, 5.0));
  const Eigen::Index coords[2] = {VX, VZ};
  const Box* s3[2] = {&s3x, &s3z};
  const Box* s2[2] = {&s2x, &s2z};
  for (int i = 0; i < 2; ++i) {
    r::Axes& bx = fig.at(0, i + 1);
    bx.title = i == 0 ? "\\dot{p}_x of the tube over time" : "\\dot{p}_z of the tube over time (z down)";
    bx.xlabel = "t [s]";
    bx.ylabel = i == 0 ? "\\dot{p}_x [m/s]" : "\\dot{p}_z [m/s]";
    bx.grid = true;
    bx.xlim = r::Range{0, t_end};
    const auto band = tube_band(cruise.mode, cruise.tube, d.r2, coords[i], t_end);
    const r::Range yr = band_range(band, -5, 6);
    bx.ylim = yr;
    r::draw_box(bx, Vector2d(-kInf, s2[i]->lower()(1)), Vector2d(kInf, s2[i]->upper()(1)), s_style(2, "S_2(r_2)"));
    r::draw_box(bx, Vector2d(-kInf, s3[i]->lower()(1)), Vector2d(kInf, s3[i]->upper()(1)), s_style(3, "S_3(r_3)"));
    r::fill_polygon(bx, band, tube_style("tube of q_2", 0.3));
    vline(bx, t_star, yr.lo, yr.hi, marker_line(et.label()));
    if (i == 1) r::text(bx, Vector2d(t_end, yr.lo), tube_note(d, d.c23) + " ", r::Anchor::BottomRight, 6.5);
  }
  return fig;
}

// --- Fig. 2 / 6 ------------------------------------------------------------------------------

r::Figure figure6(const PaperData& d) {
  if (!d.graph) throw std::runtime_error("figure6: the consistent graph was not computed");
  r::GraphSpec spec = graph_spec(*d.graph);
  if (d.graph->transitions.empty()) {  // nothing proven: show the modes, each without submodes
    for (std::size_t i = 0; i < spec.clusters.size(); ++i)
      spec.nodes.push_back({fmt::format("empty{}", i), "no proven transition", static_cast<int>(i)});
  }
  const r::GraphLayout layout = r::layout_graph(spec);
  std::string title = fmt::format("Fig. 2 / 6: consistent control mode graph ({} transitions, {} submodes, {} links)",
                                  d.graph->transitions.size(), d.graph->submode_count(), d.graph->link_count());
  if (d.graph_linearised)
    title += fmt::format("; LINEARISED modes: the sound analysis proved {} transitions", d.sound_transitions);
  // The figure is as wide as the drawing: fall back to a short title when the long one does not fit.
  if (r::measure_text(title, 9.0 * 1.2).width > layout.width)
    title = d.graph->transitions.empty() ? "Fig. 2 / 6: no transition proven" : "Fig. 2 / 6: consistent graph";
  return r::graph_figure(layout, title);
}

// --- Fig. 7 --------------------------------------------------------------------------------

r::Figure figure7_views(const PaperData& d) {
  const auto& res = d.run.result;
  if (res.states.empty()) throw std::runtime_error("figure7: the simulation recorded nothing");
  r::Scene3D s;
  s.xlabel = "p_x [m]";
  s.ylabel = "altitude \u2212p_z [m]";
  s.zlabel = "\\dot{p}_x [m/s]";
  double lo[3] = {kInf, kInf, kInf};
  double hi[3] = {-kInf, -kInf, -kInf};
  auto point = [](const Eigen::VectorXd& x) { return Vector3d(x(PX), -x(PZ), x(VX)); };
  for (const auto& x : res.states) {
    const Vector3d p = point(x);
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p(i));
      hi[i] = std::max(hi[i], p(i));
    }
  }
  for (int i = 0; i < 2; ++i) {
    const r::Range nr = r::nice_range(lo[i], hi[i], 5);
    s.limits[static_cast<std::size_t>(i)] = std::array<double, 2>{nr.lo, nr.hi};
  }
  s.limits[2] = std::array<double, 2>{std::floor(std::min(lo[2], -1.0)), 5.0};
  // The initial sets of the next modes: S_2(r_2) (next while hovering), S_3(r_3) (next while
  // cruising): slabs in \dot p_x, free in both positions (clipped to the scene).
  const Box s2 = std::get<Box>(project_product(initial_set(d.modes[1].mode, d.r2), {PX, VX}));
  const Box s3 = std::get<Box>(project_product(initial_set(d.modes[2].mode, d.r3), {PX, VX}));
  r::add_box(s, Vector3d(-kInf, -kInf, s2.lower()(1)), Vector3d(kInf, kInf, s2.upper()(1)),
             r::with_alpha(r::palette(1), 0.12), r::palette(1), "S_2(r_2)");
  r::add_box(s, Vector3d(-kInf, -kInf, s3.lower()(1)), Vector3d(kInf, kInf, s3.upper()(1)),
             r::with_alpha(r::palette(2), 0.22), r::palette(2), "S_3(r_3)");
  const r::Color stage_colors[3] = {r::rgb(0x000000), r::rgb(0x1f5fa8), r::rgb(0xc0392b)};
  for (std::size_t st = 0; st < 3; ++st) {
    std::vector<Vector3d> pts;
    for (std::size_t i : stage_samples(d.run, st, 5)) pts.push_back(point(res.states[i]));
    if (pts.size() < 2) continue;
    r::add_tube(s, pts, stage_colors[st], 2.5, fmt::format("in {} ({})", mode_markup(st), kModeNames[st]));
  }
  r::add_point(s, point(res.states.front()), r::rgb(0x000000), 6.0, "x(0)");
  for (std::size_t k = 0; k < res.switch_states.size(); ++k)
    r::add_point(s, point(res.switch_states[k]), stage_colors[k + 1], 6.0,
                 fmt::format("switch {} \u2192 {}", mode_markup(k), mode_markup(k + 1)));
  std::string times;
  for (std::size_t k = 0; k < res.switch_times.size(); ++k) times += fmt::format("{}{}", k ? " and " : "", seconds(res.switch_times[k]));
  r::Figure fig = r::make_figure(1, 3, 760, 290);
  fig.title = fmt::format("Fig. 7: the takeoff q_1 \u2192 q_2 \u2192 q_3 on the nonlinear plant (switches at t = {}), with the "
                          "next modes' initial sets",
                          times);
  const double az[3] = {-60, -120, -10};
  const double el[3] = {25, 20, 10};
  for (int i = 0; i < 3; ++i) {
    r::Axes& ax = fig.at(0, i);
    ax.title = fmt::format("azimuth {:g}\u00b0, elevation {:g}\u00b0", az[i], el[i]);
    r::Scene3D si = s;
    if (i > 0) {
      for (auto& l : si.lines) l.label.clear();
      for (auto& p : si.prisms) p.label.clear();
      for (auto& p : si.points) p.label.clear();
    }
    r::show_scene(ax, si, r::Camera{az[i], el[i]});
  }
  return fig;
}

r::Figure figure7_time_series(const PaperData& d) {
  const auto& res = d.run.result;
  if (res.states.empty()) throw std::runtime_error("figure7: the simulation recorded nothing");
  const double m_g = helicopter::Parameters{}.hover_thrust();
  r::Figure fig = r::make_figure(6, 1, 440, 620);
  fig.title = "Fig. 7 (time series): the takeoff simulation, switching at first entry";
  struct Series {
    std::string label;
    std::function<double(const Eigen::VectorXd&)> f;
  };
  struct Panel {
    std::string ylabel;
    std::vector<Series> series;
  };
  const std::vector<Panel> panels{
      {"position [m]", {{"p_x", [](const Eigen::VectorXd& x) { return x(PX); }},
                        {"altitude \u2212p_z", [](const Eigen::VectorXd& x) { return -x(PZ); }}}},
      {"velocity [m/s]", {{"\\dot{p}_x", [](const Eigen::VectorXd& x) { return x(VX); }},
                          {"\\dot{p}_z (z down)", [](const Eigen::VectorXd& x) { return x(VZ); }}}},
      {"pitch [deg]", {{"\\theta", [](const Eigen::VectorXd& x) { return x(THETA) * 180.0 / std::numbers::pi; }}}},
      {"T_M \u2212 mg [N]", {{"T_M \u2212 mg", [m_g](const Eigen::VectorXd& x) { return x(THRUST) - m_g; }}}},
      {"a_M [deg]", {{"a_M", [](const Eigen::VectorXd& x) { return x(TILT) * 180.0 / std::numbers::pi; }}}},
  };
  const double t_end = res.times.back();
  const std::size_t every = 5;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    r::Axes& ax = fig.at(static_cast<int>(p), 0);
    ax.ylabel = panels[p].ylabel;
    ax.grid = true;
    ax.xlim = r::Range{0, std::ceil(t_end / 5.0) * 5.0};
    ax.legend = panels[p].series.size() > 1 ? r::LegendPosition::Best : r::LegendPosition::None;
    double ylo = kInf, yhi = -kInf;
    for (std::size_t k = 0; k < panels[p].series.size(); ++k) {
      std::vector<double> ts, ys;
      for (std::size_t i = 0; i < res.states.size(); i += every) {
        ts.push_back(res.times[i]);
        ys.push_back(panels[p].series[k].f(res.states[i]));
      }
      ts.push_back(res.times.back());
      ys.push_back(panels[p].series[k].f(res.states.back()));
      for (double y : ys) {
        ylo = std::min(ylo, y);
        yhi = std::max(yhi, y);
      }
      r::Style st = r::series_style(static_cast<int>(k), panels[p].series[k].label);
      st.marker = r::Marker::None;
      r::plot_curve(ax, ts, ys, st);
    }
    const r::Range yr = r::nice_range(ylo, yhi, 4);
    ax.ylim = yr;
    for (double t : res.switch_times) vline(ax, t, yr.lo, yr.hi, marker_line());
  }
  r::Axes& mx = fig.at(5, 0);
  mx.ylabel = "active mode";
  mx.xlabel = "t [s]";
  mx.grid = true;
  mx.xlim = r::Range{0, std::ceil(t_end / 5.0) * 5.0};
  mx.ylim = r::Range{0.5, 3.5};
  mx.legend = r::LegendPosition::None;
  std::vector<Vector2d> steps;
  for (std::size_t i = 0; i < res.states.size(); ++i) {
    const double q = static_cast<double>(res.stage_of_sample[i] + 1);
    if (!steps.empty() && steps.back()(1) != q) steps.emplace_back(res.times[i], steps.back()(1));
    if (steps.empty() || steps.back()(1) != q || i + 1 == res.states.size()) steps.emplace_back(res.times[i], q);
  }
  r::Style ms = r::series_style(0);
  ms.marker = r::Marker::None;
  ms.line_width = 1.5;
  r::plot_curve(mx, steps, ms);
  for (std::size_t k = 0; k < 3; ++k)
    r::text(mx, Vector2d(mx.xlim->hi, static_cast<double>(k + 1)), fmt::format("{} {} ", mode_markup(k), kModeNames[k]),
            r::Anchor::Right, 7.0);
  for (std::size_t k = 0; k < res.switch_times.size(); ++k) {
    vline(mx, res.switch_times[k], 0.5, 3.5, marker_line());
    r::text(mx, Vector2d(res.switch_times[k], 0.5), fmt::format(" t = {:.2f} s", res.switch_times[k]),
            r::Anchor::BottomLeft, 7.0);
  }
  return fig;
}

}  // namespace switchyard::figures
