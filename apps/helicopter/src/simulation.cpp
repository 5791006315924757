#include <switchyard/helicopter/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph/execute.hpp>
#include <switchyard/graph/guard_export.hpp>
#include <switchyard/supervisor/supervisor.hpp>

namespace switchyard::helicopter {

namespace {

const HelicopterMode& find_mode(const std::vector<HelicopterMode>& modes, ModeKind kind) {
  for (const auto& m : modes)
    if (m.kind == kind) return m;
  throw std::invalid_argument(fmt::format("simulate_sequence: mode {} was not built", mode_name(kind)));
}

/// The guard table of the four modes with `sequence` as its plan (each step allowed its mode's
/// R_i; t* = the dwell of each switch for the Dwell rule, +inf otherwise: no overdue report).
supervisor::GuardTable sequence_guards(const std::vector<HelicopterMode>& modes, const std::vector<SequenceStep>& sequence,
                                       const NonlinearOptions& options) {
  std::vector<reach::SetpointMode> setpoint_modes;
  for (const auto& m : modes) setpoint_modes.push_back(m.mode);
  graph::Plan plan;
  for (std::size_t s = 0; s < sequence.size(); ++s) {
    const auto it = std::find_if(modes.begin(), modes.end(), [&](const HelicopterMode& m) { return m.kind == sequence[s].kind; });
    if (it == modes.end()) throw std::invalid_argument(fmt::format("simulate_sequence: mode {} was not built", mode_name(sequence[s].kind)));
    const auto index = static_cast<std::uint32_t>(it - modes.begin());
    plan.steps.push_back(graph::PlanStep{index, sequence[s].reference, it->mode.references});
    if (s > 0) {
      graph::PlanSwitch w;
      w.from = plan.steps[s - 1].mode;
      w.to = index;
      w.entry_upper = options.rule == SwitchRule::Dwell ? options.dwell[s - 1] : std::numeric_limits<double>::infinity();
      plan.switches.push_back(w);
    }
  }
  return graph::guard_table(setpoint_modes, plan);
}

}  // namespace

Eigen::VectorXd paper_initial_state(const Eigen::Vector4d& inner_deviation, const Parameters& params) {
  Eigen::VectorXd x(kStateDim);
  x << -2.0, -0.2, 1.0, 0.5, inner_deviation(0), inner_deviation(1), params.hover_thrust() + inner_deviation(2),
      inner_deviation(3);
  return x;
}

NonlinearRun simulate_sequence(const std::vector<HelicopterMode>& modes, const std::vector<SequenceStep>& sequence,
                               const Eigen::VectorXd& x0, const NonlinearOptions& options) {
  if (sequence.empty()) throw std::invalid_argument("simulate_sequence: empty sequence");
  if (x0.size() != kStateDim) throw std::invalid_argument("simulate_sequence: x0 must be 8-D (x_ex)");
  if (options.rule == SwitchRule::Dwell && options.dwell.size() + 1 < sequence.size())
    throw std::invalid_argument("simulate_sequence: the Dwell rule needs one dwell per switch");
  // The switching decisions and constraint checks are the on-line supervisor's, on a guard
  // table of the four modes and this sequence (docs/supervisor.md).
  const auto sup = std::make_shared<const supervisor::Supervisor>(sequence_guards(modes, sequence, options));
  const auto rule = options.rule == SwitchRule::Dwell ? supervisor::SwitchRule::AfterEntryTime : supervisor::SwitchRule::FirstEntry;
  // The state is augmented with a clock (coordinate 8) for the Dwell rule.
  std::vector<reach::Stage> stages;
  double clock_at_switch = 0.0;
  for (std::size_t s = 0; s < sequence.size(); ++s) {
    const HelicopterMode& hm = find_mode(modes, sequence[s].kind);
    const Controller ctrl = hm.controller;
    const std::array<double, 2> r{sequence[s].reference(0), sequence[s].reference(1)};
    reach::Stage st;
    st.mode = hm.mode.name;
    st.field = [ctrl, r](const Eigen::VectorXd& xa) {
      State<double> x;
      for (std::size_t i = 0; i < kStateDim; ++i) x[i] = xa(static_cast<Eigen::Index>(i));
      const State<double> dx = ctrl.closed_loop(x, r);
      Eigen::VectorXd out(kStateDim + 1);
      for (std::size_t i = 0; i < kStateDim; ++i) out(static_cast<Eigen::Index>(i)) = dx[i];
      out(kStateDim) = 1.0;
      return out;
    };
    const std::uint32_t mode_i = sup->table().plan_steps[s].mode;
    st.constraint = [sup, mode_i](const Eigen::VectorXd& xa) {
      return sup->constraint_membership(mode_i, {xa.data(), kStateDim}) != supervisor::Membership::Outside;
    };
    if (s + 1 < sequence.size()) {
      // The time in the stage for the Dwell rule: the clock since the previous switch was due
      // (the stage starts then when that switch happened on time, as in the paper's run).
      const double stage_start = clock_at_switch;
      if (options.rule == SwitchRule::Dwell) clock_at_switch += options.dwell[s];
      st.enter_next = [sup, s, rule, stage_start](const Eigen::VectorXd& xa) {
        return sup->check_plan_switch(s, rule, xa(kStateDim) - stage_start, {xa.data(), kStateDim}) ==
               supervisor::Refusal::None;
      };
      st.max_duration = options.max_stage_duration;
    } else {
      st.max_duration = options.final_dwell;
    }
    stages.push_back(std::move(st));
  }
  Eigen::VectorXd xa(kStateDim + 1);
  xa.head(kStateDim) = x0;
  xa(kStateDim) = 0.0;
  NonlinearRun run;
  run.sequence = sequence;
  run.result = reach::simulate(stages, xa, options.simulation);
  // Drop the clock from what we hand out.
  for (auto& x : run.result.states) x.conservativeResize(kStateDim);
  for (auto& x : run.result.switch_states) x.conservativeResize(kStateDim);
  if (run.result.final_state.size() > kStateDim) run.result.final_state.conservativeResize(kStateDim);
  if (run.result.violation) run.result.violation->state.conservativeResize(kStateDim);
  run.reached_last = run.result.completed && !run.result.violation &&
                     run.result.switch_times.size() + 1 == sequence.size();
  return run;
}

namespace {

// Uniform in the closed n-ball of radius r, or on its sphere.
Eigen::VectorXd sample_ball(std::mt19937_64& rng, int n, double r, bool on_boundary) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Eigen::VectorXd d(n);
  double norm = 0;
  do {
    for (int i = 0; i < n; ++i) d(i) = normal(rng);
    norm = d.norm();
  } while (norm < 1e-12);
  d /= norm;
  const double rho = on_boundary ? r : r * std::pow(uni(rng), 1.0 / n);
  return rho * d;
}

}  // namespace

MonteCarloTally monte_carlo(const std::vector<HelicopterMode>& modes, const std::vector<SequenceStep>& sequence,
                            const MonteCarloOptions& options, const PaperSets& sets) {
  if (sequence.empty() || sequence.front().kind != ModeKind::Hover)
    throw std::invalid_argument("monte_carlo: the sequence must start in hover (samples are drawn over S_1)");
  const Parameters params = find_mode(modes, ModeKind::Hover).controller.params;
  NonlinearOptions run_options = options.run;
  run_options.simulation.record = false;
  const std::size_t switches = sequence.size() - 1;
  MonteCarloTally tally;
  tally.runs = options.runs;
  tally.switch_min.assign(switches, std::numeric_limits<double>::infinity());
  tally.switch_max.assign(switches, -std::numeric_limits<double>::infinity());
  std::mutex mutex;
  const Eigen::Vector2d r1 = sequence.front().reference;
  tbb::parallel_for(std::size_t{0}, options.runs, [&](std::size_t k) {
    std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ULL + k);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const bool bx = uni(rng) < options.boundary_fraction;
    const bool bz = uni(rng) < options.boundary_fraction;
    const bool bi = uni(rng) < options.boundary_fraction;
    const Eigen::VectorXd ex = sample_ball(rng, 2, sets.hover_ball, bx);
    const Eigen::VectorXd ez = sample_ball(rng, 2, sets.hover_ball, bz);
    const Eigen::VectorXd ei = sample_ball(rng, 4, sets.inner_ball, bi);
    Eigen::VectorXd x0(kStateDim);
    x0 << r1(0) + ex(0), ex(1), r1(1) + ez(0), ez(1), ei(0), ei(1), params.hover_thrust() + ei(2), ei(3);
    const NonlinearRun run = simulate_sequence(modes, sequence, x0, run_options);
    std::lock_guard<std::mutex> lock(mutex);
    if (bx || bz || bi) ++tally.on_boundary;
    for (std::size_t s = 0; s < run.result.switch_times.size() && s < switches; ++s) {
      tally.switch_min[s] = std::min(tally.switch_min[s], run.result.switch_times[s]);
      tally.switch_max[s] = std::max(tally.switch_max[s], run.result.switch_times[s]);
    }
    if (run.reached_last) {
      ++tally.reached;
      return;
    }
    if (run.result.violation) ++tally.violations;
    else ++tally.stuck;
    if (tally.failures.size() < 20) tally.failures.push_back(x0);
    if (tally.first_failure.empty()) tally.first_failure = run.result.message;
  });
  return tally;
}

}  // namespace switchyard::helicopter
