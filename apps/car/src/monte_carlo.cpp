#include <switchyard/car/monte_carlo.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph/build.hpp>
#include <switchyard/reach/simulate.hpp>

namespace switchyard::car {

namespace {

const ModeSpec& spec_of(const std::string& name) {
  static const std::vector<ModeSpec> specs = mode_specs();
  for (const auto& s : specs)
    if (s.name == name) return s;
  throw std::invalid_argument(fmt::format("the car has no mode {}", name));
}

/// x ∈ S(r): the open box over [v, y - y_ref, psi].
bool in_initial(const ModeSpec& s, const Eigen::Vector2d& r, const Eigen::VectorXd& x) {
  const Eigen::Vector3d e(x(1), x(2) - r(1), x(3));
  return (e.array() > s.initial_lower.array()).all() && (e.array() < s.initial_upper.array()).all();
}

/// Distance to the boundary of X (open box over v, y, psi), per coordinate; > 0 inside.
Eigen::Vector3d margin(const ModeSpec& s, const Eigen::VectorXd& x) {
  const Eigen::Vector3d z(x(1), x(2), x(3));
  return (z - s.constraint_lower).cwiseMin(s.constraint_upper - z);
}

/// The stages of a plan under w(t) = disturbance(t); `worst` collects the margins seen.
std::vector<reach::Stage> stages_of(const PlannedRun& run, const MonteCarloOptions& o,
                                    std::function<Eigen::Vector2d(double)> disturbance, std::shared_ptr<Eigen::Vector3d> worst) {
  std::vector<reach::Stage> stages;
  for (std::size_t k = 0; k < run.modes.size(); ++k) {
    const ModeSpec& spec = spec_of(run.modes[k]);
    const Plant f{o.plant};
    const Controller c{o.plant, design_gain(spec, o.plant).K};
    const std::array<double, 2> r{run.references[k](0), run.references[k](1)};
    reach::Stage st;
    st.mode = spec.name;
    st.timed_field = [f, c, r, disturbance](double t, const Eigen::VectorXd& x) {
      const Eigen::Vector2d w = disturbance(t);
      const auto dx = closed_loop(f, c, {x(0), x(1), x(2), x(3)}, r, {w(0), w(1)});
      return Eigen::Vector4d(dx[0], dx[1], dx[2], dx[3]).eval();
    };
    st.constraint = [&spec, worst](const Eigen::VectorXd& x) {
      const Eigen::Vector3d m = margin(spec, x);
      *worst = worst->cwiseMin(m);
      return (m.array() > 0.0).all();
    };
    if (k + 1 < run.modes.size()) {
      const ModeSpec& next = spec_of(run.modes[k + 1]);
      const Eigen::Vector2d rn = run.references[k + 1];
      st.enter_next = [&next, rn](const Eigen::VectorXd& x) { return in_initial(next, rn, x); };
      st.max_duration = o.max_stage_duration;
    } else {
      st.max_duration = o.final_dwell;
    }
    stages.push_back(std::move(st));
  }
  return stages;
}

/// Run i of a Monte Carlo: x0 uniform in the open box S_first(r0) (a boundary_fraction of them
/// with one coordinate 1e-9, relative, inside a face), and w drawn afresh every
/// disturbance_hold seconds, uniform in W or (corner runs) at a corner. Deterministic in
/// (seed, i).
std::vector<reach::Stage> random_run(const PlannedRun& run, const MonteCarloOptions& o, std::size_t i,
                                     std::shared_ptr<Eigen::Vector3d> worst, Eigen::Vector4d& x0, bool& on_face) {
  const ModeSpec& first = spec_of(run.modes.front());
  const Eigen::Vector2d r0 = run.references.front();
  const std::size_t switches = run.modes.size() - 1;
  std::mt19937_64 rng(o.seed * 1000003ULL + i);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::Vector3d e;
  for (int c = 0; c < 3; ++c) e(c) = first.initial_lower(c) + U(rng) * (first.initial_upper(c) - first.initial_lower(c));
  on_face = U(rng) < o.boundary_fraction;
  if (on_face) {
    const int c = static_cast<int>(U(rng) * 3.0) % 3;
    const double lo = first.initial_lower(c), hi = first.initial_upper(c), eps = 1e-9 * (hi - lo);
    e(c) = U(rng) < 0.5 ? lo + eps : hi - eps;
  }
  x0 = Eigen::Vector4d(0.0, e(0), r0(1) + e(1), e(2));
  const bool corners = U(rng) < o.corner_fraction;
  const std::size_t pieces =
      static_cast<std::size_t>(std::ceil((o.max_stage_duration * static_cast<double>(switches) + o.final_dwell) / o.disturbance_hold)) + 2;
  auto ws = std::make_shared<std::vector<Eigen::Vector2d>>(pieces);
  for (auto& w : *ws) {
    const double a = corners ? (U(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * U(rng) - 1.0;
    const double b = corners ? (U(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * U(rng) - 1.0;
    w = Eigen::Vector2d(a * o.disturbance.speed, b * o.disturbance.lateral);
  }
  const double hold = o.disturbance_hold;
  return stages_of(run, o, [ws, hold](double t) {
    const auto k = static_cast<std::size_t>(std::max(0.0, t) / hold);
    return (*ws)[std::min(k, ws->size() - 1)];
  }, worst);
}

reach::SimulationOptions simulation_options(bool record) {
  reach::SimulationOptions s;
  s.output_step = 0.02;
  s.max_step = 0.02;
  s.abs_tol = 1e-9;
  s.rel_tol = 1e-9;
  s.event_tolerance = 1e-9;
  s.record = record;
  return s;
}

}  // namespace

PlannedRun plan_between(const graph::ModeLibrary& library, const std::string& from, const std::string& to,
                        const Eigen::Vector2d& from_reference) {
  const auto t0 = std::chrono::steady_clock::now();
  const graph::BuiltGraph built = graph::build_graph(library);
  std::vector<Box> refs;
  for (const auto& m : library.modes) refs.push_back(m.references);
  const graph::Planner planner(built.graph, refs);
  graph::PlanRequest req;
  req.from = static_cast<std::uint32_t>(library.index_of(from));
  req.to = static_cast<std::uint32_t>(library.index_of(to));
  req.from_ref = Eigen::VectorXd(from_reference);
  const graph::PlanResult res = planner.plan(req);
  if (res.status != graph::PlanStatus::Found || !res.plan)
    throw std::invalid_argument(fmt::format("no plan from {} to {}: {}", from, to, res.message));
  PlannedRun out;
  out.plan = *res.plan;
  for (const auto& s : out.plan.steps) {
    out.modes.push_back(library.modes[s.mode].name);
    out.references.push_back(Eigen::Vector2d(s.reference(0), s.reference(1)));
  }
  out.transitions = built.graph.transitions.size();
  out.submodes = built.graph.submode_count();
  out.graph_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string describe(const PlannedRun& run, const graph::ModeLibrary& library) {
  std::string s = fmt::format("graph of {} modes: {} transitions, {} submodes ({:.2f} s)\nplan:", library.modes.size(),
                              run.transitions, run.submodes, run.graph_seconds);
  for (std::size_t k = 0; k < run.modes.size(); ++k)
    s += fmt::format("{} {}(v_ref = {:.4g}, y_ref = {:.4g})", k ? " ->" : "", run.modes[k], run.references[k](0), run.references[k](1));
  s += fmt::format("\n  guaranteed time bound {:.4g} s\n", run.plan.time_bound);
  return s;
}

reach::SimulationResult simulate_plan(const PlannedRun& run, const Eigen::Vector4d& x0, const Eigen::Vector2d& w,
                                      const MonteCarloOptions& options) {
  auto worst = std::make_shared<Eigen::Vector3d>(Eigen::Vector3d::Constant(1e300));
  const auto stages = stages_of(run, options, [w](double) { return w; }, worst);
  return reach::simulate(stages, Eigen::VectorXd(x0), simulation_options(true));
}

MonteCarloTally monte_carlo(const graph::ModeLibrary& library, const PlannedRun& run, const MonteCarloOptions& o) {
  if (run.modes.empty()) throw std::invalid_argument("monte_carlo: an empty plan");
  for (const auto& name : run.modes) (void)library.index_of(name);
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t switches = run.modes.size() - 1;
  MonteCarloTally tally;
  tally.runs = o.runs;
  tally.switch_min.assign(switches, 1e300);
  tally.switch_max.assign(switches, 0.0);
  std::mutex mu;
  tbb::parallel_for(std::size_t{0}, o.runs, [&](std::size_t i) {
    auto worst = std::make_shared<Eigen::Vector3d>(Eigen::Vector3d::Constant(1e300));
    bool on_face = false;
    Eigen::Vector4d x0;
    const auto stages = random_run(run, o, i, worst, x0, on_face);
    const reach::SimulationResult res = reach::simulate(stages, Eigen::VectorXd(x0), simulation_options(false));
    const bool ok = res.completed && !res.violation && res.switch_times.size() == switches;
    std::lock_guard<std::mutex> lock(mu);
    tally.min_margin = tally.min_margin.cwiseMin(*worst);
    if (on_face) ++tally.on_boundary;
    if (ok) ++tally.reached;
    if (res.violation) ++tally.violations;
    else if (!ok) ++tally.stuck;
    double prev = 0.0;
    for (std::size_t k = 0; k < res.switch_times.size(); ++k) {
      const double d = res.switch_times[k] - prev;
      prev = res.switch_times[k];
      tally.switch_min[k] = std::min(tally.switch_min[k], d);
      tally.switch_max[k] = std::max(tally.switch_max[k], d);
    }
    if (!ok && tally.first_failure.empty())
      tally.first_failure = fmt::format("run {} from x0 = [{:.6g}, {:.6g}, {:.6g}, {:.6g}]: {}", i, x0(0), x0(1), x0(2), x0(3), res.message);
  });
  tally.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return tally;
}

std::string describe(const MonteCarloTally& t) {
  std::string s = fmt::format("Monte Carlo on the nonlinear car: {} runs ({} starting within 1e-9 of a face of S), {} reached the "
                              "target, {} violations of X_i, {} stuck ({:.1f} s)\n",
                              t.runs, t.on_boundary, t.reached, t.violations, t.stuck, t.seconds);
  for (std::size_t k = 0; k < t.switch_min.size(); ++k)
    s += fmt::format("  switch {}: after {:.4g} .. {:.4g} s in the mode\n", k + 1, t.switch_min[k], t.switch_max[k]);
  s += fmt::format("  closest approach to the boundary of X_i: v {:.4g} m/s, y {:.4g} m, psi {:.4g} rad\n", t.min_margin(0),
                   t.min_margin(1), t.min_margin(2));
  if (!t.first_failure.empty()) s += "  first failure: " + t.first_failure + "\n";
  return s;
}

}  // namespace switchyard::car

namespace switchyard::car {

std::vector<reach::SimulationResult> sample_runs(const PlannedRun& run, std::size_t count, const MonteCarloOptions& options) {
  std::vector<reach::SimulationResult> out;
  for (std::size_t i = 0; i < count; ++i) {
    auto worst = std::make_shared<Eigen::Vector3d>(Eigen::Vector3d::Constant(1e300));
    bool on_face = false;
    Eigen::Vector4d x0;
    const auto stages = random_run(run, options, i, worst, x0, on_face);
    out.push_back(reach::simulate(stages, Eigen::VectorXd(x0), simulation_options(true)));
  }
  return out;
}

}  // namespace switchyard::car
