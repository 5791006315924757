#pragma once
// Hybrid execution of a sequence of closed-loop stages (Boost.Odeint, dense output): stage i
// runs until x(t) first enters the next stage's initial set (event located by bisection), then
// stage i+1 takes over. This is the independent integrator of the Monte Carlo tests and the
// simulator of the helicopter example; it does not use the reach tubes.

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/cancelled.hpp>

namespace switchyard::reach {

/// x' = f(x), autonomous.
using VectorField = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
/// x' = f(t, x), t the absolute time of the execution.
using TimedVectorField = std::function<Eigen::VectorXd(double, const Eigen::VectorXd&)>;
/// A membership test x ∈ S (an initial set, a constraint set).
using StatePredicate = std::function<bool(const Eigen::VectorXd&)>;

/// One stage of a hybrid execution: the plant under mode `mode` with its reference fixed.
struct Stage {
  std::string mode;
  VectorField field;             ///< used when timed_field is empty
  TimedVectorField timed_field;  ///< takes precedence over field when set
  /// Membership in the NEXT stage's initial set S_{i+1}(r_{i+1}); the switch happens at the
  /// first time it holds. Leave empty for the last stage.
  StatePredicate enter_next;
  /// x ∈ X_i; empty means unconstrained. A violation stops the execution.
  StatePredicate constraint;
  /// The stage gives up (the execution stops, not completed) after this long without entering
  /// the next set. For the last stage: how long it runs (default: the options' final_dwell).
  double max_duration = std::numeric_limits<double>::infinity();
};

struct SimulationOptions {
  double output_step = 0.01;      ///< spacing of the recorded samples (and of event checks)
  double max_step = 0.01;         ///< largest integrator step (events cannot hide between checks wider than this)
  double abs_tol = 1e-10;         ///< dopri5 error tolerances
  double rel_tol = 1e-10;
  double event_tolerance = 1e-10;  ///< bisection stops when the bracket is this narrow (seconds)
  double final_dwell = 10.0;      ///< the last stage runs this long when its max_duration is infinite
  bool record = true;             ///< false: keep only switch times/states and violations (Monte Carlo)
  /// Checked before every integrator step: once set, simulate throws Cancelled (cancelled.hpp).
  const std::atomic<bool>* cancel = nullptr;
};

struct ConstraintViolation {
  std::size_t stage = 0;  ///< index of the stage whose X_i was left
  double time = 0.0;      ///< first time found outside (within event_tolerance after the exit)
  Eigen::VectorXd state;
};

struct SimulationResult {
  std::vector<double> times;             ///< recorded samples (output_step apart, plus event times)
  std::vector<Eigen::VectorXd> states;
  std::vector<std::size_t> stage_of_sample;  ///< which stage was active at each sample
  /// switch_times[i]: time of the switch from stage i to stage i+1 (x first inside the next
  /// initial set, located to event_tolerance; the state there satisfies enter_next).
  std::vector<double> switch_times;
  std::vector<Eigen::VectorXd> switch_states;
  std::optional<ConstraintViolation> violation;
  bool completed = false;  ///< every switch happened, no violation, last stage ran to its end
  double final_time = 0.0;
  Eigen::VectorXd final_state;
  std::string message;  ///< why the execution stopped
};

/// Runs the stages from x0 at t = 0. Preconditions (std::invalid_argument otherwise): at least
/// one stage, every stage has a field, every stage but the last has enter_next, x0 finite.
/// The constraint of a stage is checked at every sample and between samples by bisection; a
/// stage whose next initial set already holds x at its start switches at once (time 0 dwell).
SimulationResult simulate(const std::vector<Stage>& stages, const Eigen::VectorXd& x0,
                          const SimulationOptions& options = {});

/// x' = F x + g (e.g. linear error dynamics written in state coordinates).
VectorField affine_field(Eigen::MatrixXd F, Eigen::VectorXd g);

/// The tracked coordinates obey e' = A e + B w(t) with e = x[tracked] − x_star[tracked]; the
/// other coordinates follow free_rate (x'[free] = free_rate(x), zero when empty). w(t) is
/// given as a function of time (zero when empty).
TimedVectorField error_dynamics_field(Eigen::MatrixXd A, Eigen::MatrixXd B, std::vector<Eigen::Index> tracked,
                                      Eigen::VectorXd x_star,
                                      std::function<Eigen::VectorXd(double)> w = {},
                                      VectorField free_rate = {});

/// A nonlinear plant x' = f(x, u) under a controller u = k(x, r) with the reference fixed.
using Plant = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;
using Controller = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& r)>;
VectorField closed_loop(Plant plant, Controller controller, Eigen::VectorXd r);

}  // namespace switchyard::reach
