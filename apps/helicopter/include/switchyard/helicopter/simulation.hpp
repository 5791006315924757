#pragma once
// Executing a mode sequence on the NONLINEAR plant (2.3)-(2.4) with the mode controllers, with
// reach::simulate (Boost.Odeint dopri5, event location by bisection), and the Monte Carlo
// validation of a plan over S_1(r_1) × S_in.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/helicopter/modes.hpp>
#include <switchyard/reach/simulate.hpp>

namespace switchyard::helicopter {

/// One visit of a mode with its constant reference.
struct SequenceStep {
  ModeKind kind = ModeKind::Hover;
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();
};

/// When a stage hands over to the next one.
enum class SwitchRule {
  /// At the first time x(t) ∈ S_{i+1}(r_{i+1}) (the rule, Figure 7's caption).
  FirstEntry,
  /// At the guaranteed entry time: once the stage has run for its t* (the tube's bound, from
  /// the transition) and x(t) ∈ S_{i+1}(r_{i+1}). `dwell` gives t* per switch.
  Dwell,
};

struct NonlinearOptions {
  reach::SimulationOptions simulation;
  SwitchRule rule = SwitchRule::FirstEntry;
  std::vector<double> dwell;   ///< Dwell rule: the dwell of each switch (seconds)
  double max_stage_duration = 300.0;  ///< a stage that has not switched by then gives up
  double final_dwell = 20.0;          ///< the last stage runs this long
};

/// A run on the nonlinear plant. Samples are 8-D states (x_ex).
struct NonlinearRun {
  reach::SimulationResult result;
  std::vector<SequenceStep> sequence;
  bool reached_last = false;  ///< every switch happened and no constraint was violated
};

/// modes: the four built modes in kAllModes order (their sets give S_i and X_i).
NonlinearRun simulate_sequence(const std::vector<HelicopterMode>& modes, const std::vector<SequenceStep>& sequence,
                               const Eigen::VectorXd& x0, const NonlinearOptions& options = {});

/// The paper's initial state (Section 5): p_x = -2, v_x = -0.2, p_z = 1, v_z = 0.5 and the inner
/// state x_in = trim + inner_deviation (a point of S_in; default: trim itself).
Eigen::VectorXd paper_initial_state(const Eigen::Vector4d& inner_deviation = Eigen::Vector4d::Zero(),
                                    const Parameters& params = {});

struct MonteCarloOptions {
  std::size_t runs = 10000;
  std::uint64_t seed = 2001;
  /// Fraction of samples put exactly on the boundary of the balls of S_1(r_1) (and of S_in).
  double boundary_fraction = 0.25;
  NonlinearOptions run;  ///< record is switched off
};

struct MonteCarloTally {
  std::size_t runs = 0;
  std::size_t reached = 0;          ///< reached the last mode, no violation
  std::size_t violations = 0;       ///< left some X_i
  std::size_t stuck = 0;            ///< a stage never switched (max_stage_duration)
  std::size_t on_boundary = 0;      ///< samples with some coordinate block on its ball's boundary
  std::vector<double> switch_min, switch_max;  ///< per switch, over the runs that made it
  std::vector<Eigen::VectorXd> failures;       ///< up to 20 failing initial states
  std::string first_failure;                   ///< message of the first failure
};

/// Initial states: (p_x - r_1x, v_x), (p_z - r_1z, v_z) in the closed disks of radius ε_1 (uniform,
/// boundary_fraction of them on the circle), x_in in the closed ball S_in likewise. Runs in
/// parallel (oneTBB); deterministic for a seed.
MonteCarloTally monte_carlo(const std::vector<HelicopterMode>& modes, const std::vector<SequenceStep>& sequence,
                            const MonteCarloOptions& options = {}, const PaperSets& sets = {});

}  // namespace switchyard::helicopter
