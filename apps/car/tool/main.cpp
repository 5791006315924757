// switchyard_car_tool: the car example (docs/modelling.md, "A worked example: a car").
//   modes                    design, linearise and bound the modes; print gains and remainders
//   write-library [PATH]     the same, and save the mode library (default apps/car/car.toml)
//   monte-carlo LIB FROM TO V_REF Y_REF [RUNS] [SEED]
//                            plan FROM -> TO on LIB's graph (FROM's reference fixed), then run
//                            the plan on the nonlinear plant from random states of S_FROM(r)
//                            under random disturbances; prints the tally, exit 1 on a failure
//   figure LIB OUT RUNS      the first RUNS of that Monte Carlo (right -> fast_right from
//                            r = [13, 0]) drawn on the road and over time (PNG, SVG or PDF)
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <fmt/format.h>

#include <switchyard/car/modes.hpp>
#include <switchyard/car/monte_carlo.hpp>
#if defined(SWITCHYARD_HAVE_RENDER)
#include <switchyard/render/draw.hpp>
#include <switchyard/render/output.hpp>
#include <switchyard/render/style.hpp>
#endif

using namespace switchyard;
using namespace switchyard::car;

namespace {

void print_mode(const CarMode& m) {
  fmt::print("{} (v_ref in [{}, {}], y_ref in [{}, {}]), built in {:.2f} s\n", m.spec.name, m.spec.speed_lower, m.spec.speed_upper,
             m.spec.lane_lower, m.spec.lane_upper, m.seconds);
  fmt::print("  LQR gain K (rows a, kappa; columns e_v, e_y, psi), CARE residual {:.2g}:\n", m.lqr.relative_residual);
  for (int i = 0; i < 2; ++i) fmt::print("    {:10.5f} {:10.5f} {:10.5f}\n", m.lqr.K(i, 0), m.lqr.K(i, 1), m.lqr.K(i, 2));
  fmt::print("  {}", m.regulator.report);
  const auto& rb = m.regulator.remainder;
  fmt::print("  regions and remainder bounds per piece (remainder rows in tracked order {}):\n", rb.rows.size());
  for (std::size_t q = 0; q < rb.regions.size(); ++q) {
    fmt::print("    t < {:>5.4g}: Omega", rb.piece_ends[q]);
    for (Eigen::Index a = 0; a < rb.regions[q].size(); ++a) fmt::print(" [{:.3g}, {:.3g}]", rb.regions[q](a).lower(), rb.regions[q](a).upper());
    fmt::print("  g");
    for (Eigen::Index a = 0; a < rb.remainders[q].size(); ++a)
      fmt::print(" [{:.3g}, {:.3g}]", rb.remainders[q](a).lower(), rb.remainders[q](a).upper());
    fmt::print("\n");
  }
}


#if defined(SWITCHYARD_HAVE_RENDER)
namespace r = switchyard::render;

std::string markup(const std::string& name) {
  std::string out;
  for (char c : name) out += c == '_' ? std::string("\\_") : std::string(1, c);
  return out;
}

/// Nonlinear runs of the plan: the road (y over s, lane lines and X's lateral bounds) and the
/// speed over time, each stage in its own style.
int draw_runs(const graph::ModeLibrary& lib, const std::filesystem::path& out, std::size_t count) {
  const PlannedRun plan = plan_between(lib, "right", "fast_right", Eigen::Vector2d(13.0, 0.0));
  const std::vector<reach::SimulationResult> runs = sample_runs(plan, count);
  r::Figure fig = r::make_figure(2, 1, 520, 420);
  r::Axes& road = fig.at(0, 0);
  r::Axes& speed = fig.at(1, 0);
  std::string seq;
  for (const auto& m : plan.modes) seq += (seq.empty() ? "" : " \\to ") + markup(m);
  road.title = fmt::format("{} nonlinear runs of the plan {} (w random in W)", count, seq);
  road.xlabel = "s (m)";
  road.ylabel = "y (m)";
  speed.xlabel = "t (s)";
  speed.ylabel = "v (m/s)";
  road.legend = r::LegendPosition::Outside;
  speed.legend = r::LegendPosition::Outside;
  double s_max = 0, t_max = 0;  // the lines span the runs' s; the road panel shows its first 250 m
  for (const auto& run : runs) {
    s_max = std::max(s_max, run.final_state(0));
    t_max = std::max(t_max, run.final_time);
  }
  auto hline = [](r::Axes& ax, double x1, double y, r::Style st) { r::plot_curve(ax, {{0.0, y}, {x1, y}}, st); };
  r::Style edge{.line = r::black, .line_width = 1.2, .label = "road edge"};
  hline(road, s_max, -1.75, edge);
  edge.label.clear();
  hline(road, s_max, 5.25, edge);
  hline(road, s_max, 1.75, r::Style{.line = r::black, .line_width = 0.6, .dash = r::Dash::Dashed, .label = "lane line"});
  r::Style bound{.line = r::Color{0.55, 0.55, 0.55, 1.0}, .line_width = 0.8, .dash = r::Dash::Dotted, .label = "X_i: y bounds"};
  hline(road, s_max, -1.6, bound);
  bound.label.clear();
  hline(road, s_max, 5.1, bound);
  std::vector<bool> labelled(plan.modes.size(), false);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& run = runs[k];
    for (std::size_t st = 0; st < plan.modes.size(); ++st) {
      std::vector<Eigen::Vector2d> sy, tv;
      for (std::size_t i = 0; i < run.times.size(); ++i) {
        const bool mine = run.stage_of_sample[i] == st;
        const bool joins = i + 1 < run.times.size() && run.stage_of_sample[i + 1] == st && !mine;  // the switch point
        if (!mine && !joins) continue;
        sy.emplace_back(run.states[i](0), run.states[i](2));
        tv.emplace_back(run.times[i], run.states[i](1));
      }
      if (sy.size() < 2) continue;
      r::Style style = r::series_style(static_cast<int>(st), labelled[st] ? "" : "in " + markup(plan.modes[st]));
      labelled[st] = true;
      style.marker = r::Marker::None;
      style.line_width = 0.7;
      r::plot_curve(road, sy, style);
      r::plot_curve(speed, tv, style);
    }
  }
  road.xlim = r::Range{0.0, std::min(s_max, 250.0)};  // the manoeuvres; afterwards the runs hold the lane
  speed.xlim = r::Range{0.0, t_max};
  r::save(fig, out);
  fmt::print("wrote {} ({} runs)\n", out.string(), count);
  return 0;
}
#endif
}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "modes" || cmd == "write-library") {
      std::vector<CarMode> modes;
      for (const ModeSpec& s : mode_specs()) {
        modes.push_back(build_mode(s));
        print_mode(modes.back());
        std::fflush(stdout);
      }
      if (cmd == "write-library") {
        const std::filesystem::path path = argc > 2 ? std::filesystem::path(argv[2]) : default_library_path();
        graph::save_library(car_library(modes), path);
        fmt::print("wrote {}\n", path.string());
      }
      return 0;
    }
    if (cmd == "monte-carlo" && argc >= 7) {
      const graph::ModeLibrary lib = graph::load_library(argv[2]);
      MonteCarloOptions o;
      if (argc > 7) o.runs = static_cast<std::size_t>(std::strtoull(argv[7], nullptr, 10));
      if (argc > 8) o.seed = std::strtoull(argv[8], nullptr, 10);
      const PlannedRun plan = plan_between(lib, argv[3], argv[4], Eigen::Vector2d(std::atof(argv[5]), std::atof(argv[6])));
      fmt::print("{}", describe(plan, lib));
      const MonteCarloTally t = monte_carlo(lib, plan, o);
      fmt::print("{}", describe(t));
      return t.reached == t.runs ? 0 : 1;
    }
    if (cmd == "figure" && argc == 5) {
#if defined(SWITCHYARD_HAVE_RENDER)
      return draw_runs(graph::load_library(argv[2]), argv[3], static_cast<std::size_t>(std::strtoull(argv[4], nullptr, 10)));
#else
      std::fprintf(stderr, "switchyard_car_tool: built without the render module\n");
      return 2;
#endif
    }
    std::fprintf(stderr,
                 "usage: switchyard_car_tool modes | write-library [PATH] | monte-carlo LIB FROM TO V_REF Y_REF [RUNS] [SEED] | figure LIB OUT RUNS\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "switchyard_car_tool: %s\n", e.what());
    return 1;
  }
}
