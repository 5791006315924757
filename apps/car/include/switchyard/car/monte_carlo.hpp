#pragma once
// The Monte Carlo check of a plan on the NONLINEAR car (docs/modelling.md): the plan from the
// library's consistent graph, executed by reach::simulate (Boost.Odeint dopri5, switching at the
// first time x ∈ S_next(r_next), located by bisection) on f(x, k(x, r)) + [0, w_v, w_y, 0]
// from random states of S_first(r_first) under random piecewise-constant disturbances within
// their bounds. The sets are checked with the modes' specs (plain box comparisons, independent
// of the analysis), the gains recomputed by design_gain.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/car/modes.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/reach/simulate.hpp>

namespace switchyard::car {

/// A plan found on the library's graph, as names and references.
struct PlannedRun {
  graph::Plan plan;
  std::vector<std::string> modes;
  std::vector<Eigen::Vector2d> references;
  std::size_t transitions = 0;  ///< of the graph, for reports
  std::size_t submodes = 0;
  double graph_seconds = 0;
};

/// Builds the graph of `library` and plans `from` -> `to` with the fewest switches and the
/// first reference fixed; throws std::invalid_argument when no plan exists (with its message).
PlannedRun plan_between(const graph::ModeLibrary& library, const std::string& from, const std::string& to,
                        const Eigen::Vector2d& from_reference);
std::string describe(const PlannedRun& run, const graph::ModeLibrary& library);

struct MonteCarloOptions {
  std::size_t runs = 10000;
  std::uint64_t seed = 2026;
  double boundary_fraction = 0.25;  ///< initial states with one coordinate within 1e-9 of a face of S
  double corner_fraction = 0.25;    ///< runs whose disturbance takes only corner values of W
  double disturbance_hold = 0.5;    ///< w is constant on [k h, (k + 1) h), a fresh draw each time
  double final_dwell = 20.0;        ///< the last mode runs this long
  /// A stage that has not switched by then gives up; at most the remainder's verified_until.
  double max_stage_duration = 30.0;
  Parameters plant;
  Disturbance disturbance;
};

struct MonteCarloTally {
  std::size_t runs = 0;
  std::size_t reached = 0;     ///< every switch happened, no X_i left, the last mode ran final_dwell
  std::size_t violations = 0;  ///< left some X_i
  std::size_t stuck = 0;       ///< a stage never switched within max_stage_duration
  std::size_t on_boundary = 0;
  std::vector<double> switch_min, switch_max;  ///< per switch: time spent in the mode before it
  /// The smallest distance to the boundary of X_i seen at the samples, per coordinate v, y, psi
  /// (over all runs and stages; positive: inside).
  Eigen::Vector3d min_margin = Eigen::Vector3d::Constant(1e300);
  std::string first_failure;
  double seconds = 0;
};

MonteCarloTally monte_carlo(const graph::ModeLibrary& library, const PlannedRun& run, const MonteCarloOptions& options = {});
std::string describe(const MonteCarloTally& tally);

/// The first `count` runs of monte_carlo(…, options) (the same initial states and disturbances),
/// recorded every 0.02 s (for the figures).
std::vector<reach::SimulationResult> sample_runs(const PlannedRun& run, std::size_t count, const MonteCarloOptions& options = {});

/// One recorded run (for the tests): from x0 with w(t) = the given constant.
reach::SimulationResult simulate_plan(const PlannedRun& run, const Eigen::Vector4d& x0, const Eigen::Vector2d& w,
                                      const MonteCarloOptions& options = {});

}  // namespace switchyard::car
