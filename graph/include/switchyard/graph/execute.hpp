#pragma once
// Running a plan on the closed-loop error dynamics of its modes with reach::simulate:
// Proposition 1 in practice.

#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include <switchyard/graph/library.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/reach/simulate.hpp>

namespace switchyard::graph {

/// x ∈ S_i(r) = initial_base ⊕ {initial_shift r}: proven membership (Unknown counts as out).
bool in_initial_set(const reach::SetpointMode& mode, const Eigen::VectorXd& r, const Eigen::VectorXd& x);
/// x ∈ X_i, unless proven outside (Unknown, within rounding of the boundary, counts as in).
bool in_constraints(const reach::SetpointMode& mode, const Eigen::VectorXd& x);

/// A point of S_i(r): the centre of every block (its x*(r) part for free coordinates), or, with
/// `rng`, a uniformly random point of each Box/Ball/Zonotope block kept 2 % inside its boundary.
/// Unbounded box coordinates use a window of width 2. Throws std::invalid_argument for an
/// H-polytope block.
Eigen::VectorXd sample_initial_state(const reach::SetpointMode& mode, const Eigen::VectorXd& r, std::mt19937_64* rng = nullptr);

/// The start of `switchyard simulate` and Python's simulate when none is given: each block of
/// S_i(r) at 90 % of its extent from its centre along its last coordinate (+), a stated point
/// of S_i that is not the equilibrium; the centre when that point is not proven inside.
Eigen::VectorXd default_start_state(const reach::SetpointMode& mode, const Eigen::VectorXd& r);

struct ExecuteOptions {
  reach::SimulationOptions simulation;
  /// w(t) for step k of the plan (zero when empty): must stay inside the mode's disturbance
  /// bound for the guarantee to apply.
  std::function<Eigen::VectorXd(std::size_t step, double t)> disturbance;
  /// Free coordinates evolve by this rate (zero when empty): a plant's kinematics, such as
  /// position' = velocity, which the error dynamics do not describe.
  reach::VectorField free_rate;
  /// Extra time allowed beyond the entry-time bound t* of each switch before a stage gives up.
  double slack = 1.0;
};

/// One stage per plan step: the error dynamics of the mode around x*(r_i), switching when the
/// on-line supervisor (switchyard::supervisor, on guard_table(library.modes, plan)) permits
/// the switch into step i+1 (first entry: x ∈ S_{i+1}(r_{i+1}) proven on its guard), the stage
/// giving up after t* + slack, X_i left when the supervisor proves x outside. Throws
/// std::invalid_argument for a plan of another library or a reference outside its allowed set.
std::vector<reach::Stage> plan_stages(const ModeLibrary& library, const Plan& plan, const ExecuteOptions& options = {});

/// reach::simulate(plan_stages(...), x0).
reach::SimulationResult execute_plan(const ModeLibrary& library, const Plan& plan, const Eigen::VectorXd& x0,
                                     const ExecuteOptions& options = {});

}  // namespace switchyard::graph
