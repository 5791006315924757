#pragma once
// Small mode builders shared by the reach tests.
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach.hpp>

namespace reach_test {
using namespace switchyard;
using namespace switchyard::reach;

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r(i++) = x;
  return r;
}

/// Scalar mode: x' = -a (x - r), S(r) = r + [-eps, eps] (moving) or the fixed interval [lo, hi].
inline SetpointMode scalar_mode(const char* name, double a, Box refs, double eps, bool moving, double lo = 0,
                                double hi = 0, Boundary b = Boundary::Open, double xlo = -100, double xhi = 100) {
  SetpointMode m{.name = name,
                 .state_names = {"x"},
                 .references = refs,
                 .equilibrium_offset = vec({0.0}),
                 .equilibrium_map = Eigen::MatrixXd::Identity(1, 1),
                 .tracked = {0},
                 .dynamics = {Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Zero(1, 1), {}},
                 .initial_base = ProductSet(1),
                 .initial_shift = Eigen::MatrixXd::Zero(1, 1),
                 .constraints = ProductSet(1)};
  if (moving) {
    m.initial_base.add({0}, Box(vec({-eps}), vec({eps}), b));
    m.initial_shift(0, 0) = 1.0;
  } else {
    m.initial_base.add({0}, Box(vec({lo}), vec({hi}), b));
  }
  m.constraints.add({0}, Box(vec({xlo}), vec({xhi}), Boundary::Open));
  return m;
}

}  // namespace reach_test

#include <random>

namespace reach_test {

/// A point of S(r) = base ⊕ shift r: interior points, and with probability `edge` a point within
/// 1e-9 (relative) of the boundary (sphere points, box vertices). Free coordinates in [-50, 50].
inline Eigen::VectorXd sample_initial(const SetpointMode& m, const Eigen::VectorXd& r, std::mt19937_64& rng,
                                      double edge = 0.3) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::VectorXd x(m.state_dim());
  for (Eigen::Index c = 0; c < x.size(); ++c) x(c) = 50.0 * U(rng);
  const bool on_edge = std::uniform_real_distribution<double>(0, 1)(rng) < edge;
  for (const auto& e : m.initial_base.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    Eigen::VectorXd y(d);
    if (const auto* b = std::get_if<Ball>(&e.set)) {
      for (Eigen::Index l = 0; l < d; ++l) y(l) = N(rng);
      y.normalize();
      const double rad = on_edge ? (1.0 - 1e-9) : std::pow(std::uniform_real_distribution<double>(0, 1)(rng), 1.0 / static_cast<double>(d)) * (1.0 - 1e-12);
      y = b->center() + b->radius() * rad * y;
    } else if (const auto* bx = std::get_if<Box>(&e.set)) {
      for (Eigen::Index l = 0; l < d; ++l) {
        const double lo = bx->lower()(l), hi = bx->upper()(l);
        if (!std::isfinite(lo) || !std::isfinite(hi)) {
          y(l) = 50.0 * U(rng);
          continue;
        }
        const double u = on_edge ? (U(rng) < 0 ? -1.0 : 1.0) * (1.0 - 1e-9) : U(rng) * (1.0 - 1e-12);
        y(l) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u;
      }
    } else {
      continue;
    }
    for (Eigen::Index l = 0; l < d; ++l) x(e.coords[static_cast<std::size_t>(l)]) = y(l);
  }
  return x + m.initial_shift * r;
}

/// x ∈ S(r) exactly (point containment in the base set of x − shift r).
inline bool in_initial(const SetpointMode& m, const Eigen::VectorXd& r, const Eigen::VectorXd& x) {
  return contains(m.initial_base, x - m.initial_shift * r).holds();
}

/// A random piecewise-constant disturbance w(t) ∈ W(t) (vertices of the generator cube,
/// switched every `hold` seconds).
inline std::function<Eigen::VectorXd(double)> random_disturbance(const SetpointMode& m, std::uint64_t seed,
                                                                  double hold = 0.37) {
  auto pieces = m.dynamics.disturbance;
  return [pieces, seed, hold](double t) -> Eigen::VectorXd {
    std::size_t q = 0;
    while (q + 1 < pieces.size() && !(t < pieces[q].until)) ++q;
    const auto& W = pieces[q].set;
    // splitmix64 of (seed, interval index): cheap and reproducible.
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(std::floor(t / hold)) + 1;
    Eigen::VectorXd w = W.center();
    for (Eigen::Index j = 0; j < W.num_generators(); ++j) {
      z += 0x9E3779B97F4A7C15ULL;
      std::uint64_t y = z;
      y = (y ^ (y >> 30)) * 0xBF58476D1CE4E5B9ULL;
      y = (y ^ (y >> 27)) * 0x94D049BB133111EBULL;
      y ^= y >> 31;
      w += ((y >> 11) & 1 ? 1.0 : -1.0) * W.generators().col(j);
    }
    return w;
  };
}

/// Monte Carlo check of a Consistent verdict, with an independent integrator (Odeint):
/// every sampled state stays in X_i until it first enters S_j(r_j), enters no earlier than
/// entry_lower, and is inside S_j(r_j) at t* = entry_upper (when the verdict set aside the
/// states already in S_j: only for those that start outside). Returns the number of violations.
struct Tally {
  int samples = 0;
  int violations = 0;
  double latest_first_entry = 0.0;
};
inline Tally monte_carlo(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& ri,
                         const Eigen::VectorXd& rj, const ConsistencyResult& res, int n, std::uint64_t seed) {
  Tally tally;
  std::mt19937_64 rng(seed);
  const double tstar = res.entry_upper;
  for (int s = 0; s < n; ++s) {
    const Eigen::VectorXd x0 = sample_initial(from, ri, rng);
    if (!in_initial(from, ri, x0)) continue;  // rounding at the boundary: not a sample of S_i
    ++tally.samples;
    // A verdict that set aside the states already in S_j: those entered at t = 0 (checked).
    if (!res.inside_at_t_star && in_initial(to, rj, x0)) continue;
    auto field = error_dynamics_field(from.dynamics.A, from.dynamics.B, from.tracked, from.equilibrium(ri),
                                      random_disturbance(from, seed + static_cast<std::uint64_t>(s)));
    auto X = [&](const Eigen::VectorXd& x) { return contains(from.constraints, x).holds(); };
    // Stage 1 runs to t* (never switching), recording the first entry and the state at t*.
    double first_entry = -1.0;
    Stage st{.mode = from.name, .field = {}, .timed_field = field, .enter_next = {}, .constraint = X,
             .max_duration = tstar};
    SimulationOptions so;
    so.record = true;
    so.output_step = 0.01;
    so.max_step = 0.01;
    so.final_dwell = tstar;
    const auto run = simulate({st}, x0, so);
    bool bad = run.violation.has_value() && run.violation->time <= tstar;
    for (std::size_t q = 0; q < run.times.size(); ++q)
      if (first_entry < 0 && in_initial(to, rj, run.states[q])) first_entry = run.times[q];
    if (first_entry >= 0 && first_entry + 0.01 < res.entry_lower) bad = true;
    if (!in_initial(to, rj, run.final_state)) bad = true;
    if (first_entry > tally.latest_first_entry) tally.latest_first_entry = first_entry;
    if (bad) ++tally.violations;
  }
  return tally;
}

}  // namespace reach_test
