#include <switchyard/reach/simulate.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

namespace switchyard::reach {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

Eigen::VectorXd to_eigen(const State& s) {
  return Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
}
State to_std(const Eigen::VectorXd& v) { return State(v.data(), v.data() + v.size()); }

bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

}  // namespace

SimulationResult simulate(const std::vector<Stage>& stages, const Eigen::VectorXd& x0,
                          const SimulationOptions& options) {
  if (stages.empty()) throw std::invalid_argument("simulate: expected at least one stage");
  if (!all_finite(x0)) throw std::invalid_argument("simulate: x0 must be finite");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (!stages[i].field && !stages[i].timed_field)
      throw std::invalid_argument(fmt::format("simulate: stage {} ('{}') has no vector field", i, stages[i].mode));
    if (i + 1 < stages.size() && !stages[i].enter_next)
      throw std::invalid_argument(fmt::format(
          "simulate: stage {} ('{}') is not the last one and needs enter_next (the next initial set)", i,
          stages[i].mode));
  }
  if (!(options.output_step > 0) || !(options.max_step > 0) || !(options.event_tolerance > 0))
    throw std::invalid_argument("simulate: output_step, max_step and event_tolerance must be > 0");

  SimulationResult res;
  const auto n = static_cast<std::size_t>(x0.size());
  double t = 0.0;
  Eigen::VectorXd x = x0;
  auto record = [&](double tt, const Eigen::VectorXd& xx, std::size_t stage) {
    if (!options.record) return;
    res.times.push_back(tt);
    res.states.push_back(xx);
    res.stage_of_sample.push_back(stage);
  };

  for (std::size_t si = 0; si < stages.size(); ++si) {
    const Stage& st = stages[si];
    const bool last = si + 1 == stages.size();
    const double t_start = t;
    double duration = st.max_duration;
    if (last && !std::isfinite(duration)) duration = options.final_dwell;
    const double t_end = t_start + duration;
    auto sys = [&st](const State& xs, State& dx, double tt) {
      const Eigen::VectorXd xe = to_eigen(xs);
      const Eigen::VectorXd d = st.timed_field ? st.timed_field(tt, xe) : st.field(xe);
      if (static_cast<std::size_t>(d.size()) != xs.size())
        throw std::invalid_argument(fmt::format("simulate: stage '{}' field returned size {}, expected {}", st.mode,
                                                d.size(), xs.size()));
      dx.assign(d.data(), d.data() + d.size());
    };
    auto inside_next = [&](const Eigen::VectorXd& xx) { return !last && st.enter_next(xx); };
    auto violates = [&](const Eigen::VectorXd& xx) { return st.constraint && !st.constraint(xx); };

    record(t, x, si);
    if (violates(x)) {
      res.violation = ConstraintViolation{si, t, x};
      res.message = fmt::format("stage '{}' starts outside its constraint set", st.mode);
      res.final_time = t;
      res.final_state = x;
      return res;
    }
    if (inside_next(x)) {
      res.switch_times.push_back(t);
      res.switch_states.push_back(x);
      continue;
    }

    auto stepper = odeint::make_dense_output(options.abs_tol, options.rel_tol, options.max_step,
                                             odeint::runge_kutta_dopri5<State>());
    State xs = to_std(x);
    stepper.initialize(xs, t, std::min(options.max_step, options.output_step));
    State tmp(n);
    auto state_at = [&](double tt) {
      stepper.calc_state(tt, tmp);
      return to_eigen(tmp);
    };
    // Bisection on [a, b] for the first time a predicate holds (false at a, true at b).
    auto bisect = [&](double a, double b, const auto& pred) {
      while (b - a > options.event_tolerance) {
        const double m = 0.5 * (a + b);
        if (pred(state_at(m))) b = m; else a = m;
      }
      return b;
    };
    // Next grid point strictly after tt on the global output grid.
    auto next_grid = [&](double tt) {
      return (std::floor(tt / options.output_step + 1e-9) + 1.0) * options.output_step;
    };

    double t_prev = t;  // last checked time (predicates false there)
    bool switched = false;
    bool stopped = false;
    while (!switched && !stopped) {
      if (t_prev >= t_end) {
        if (last) {
          res.completed = true;
          res.message = "all switches done; the last stage ran to its end";
        } else {
          res.message = fmt::format("stage '{}' did not enter the next initial set within {} s", st.mode, duration);
        }
        stopped = true;
        break;
      }
      if (cancel_requested(options.cancel)) throw Cancelled("simulate: cancelled");
      const auto [t0, t1] = stepper.do_step(sys);
      (void)t0;
      // Check points: the output grid inside (t_prev, min(t1, t_end)], then t1 itself.
      const double t_hi = std::min(t1, t_end);
      double tc = next_grid(t_prev);
      while (true) {
        bool on_grid = true;
        const bool at_end = tc >= t_hi;
        if (at_end) {
          on_grid = std::abs(tc - t_hi) <= 1e-9 * options.output_step;
          tc = t_hi;
        }
        const Eigen::VectorXd xc = state_at(tc);
        if (!xc.allFinite()) {
          res.message = fmt::format("stage '{}': the state became non-finite at t = {}", st.mode, tc);
          res.final_time = tc;
          res.final_state = xc;
          return res;
        }
        const bool viol = violates(xc);
        const bool entered = inside_next(xc);
        if (viol || entered) {
          const double tv = viol ? bisect(t_prev, tc, violates) : std::numeric_limits<double>::infinity();
          const double te = entered ? bisect(t_prev, tc, inside_next) : std::numeric_limits<double>::infinity();
          if (tv <= te) {
            const Eigen::VectorXd xv = state_at(tv);
            record(tv, xv, si);
            res.violation = ConstraintViolation{si, tv, xv};
            res.message = fmt::format("stage '{}' left its constraint set at t = {}", st.mode, tv);
            res.final_time = tv;
            res.final_state = xv;
            return res;
          }
          x = state_at(te);
          t = te;
          record(t, x, si);
          res.switch_times.push_back(t);
          res.switch_states.push_back(x);
          switched = true;
          break;
        }
        if (on_grid) record(tc, xc, si);
        t_prev = tc;
        x = xc;
        t = tc;
        if (at_end) break;
        tc = next_grid(tc);
      }
    }
    if (stopped) {
      res.final_time = t;
      res.final_state = x;
      return res;
    }
  }
  // Every stage switched, including possibly at time 0; the last stage is handled above unless
  // it was skipped, which cannot happen (the last stage never switches).
  res.final_time = t;
  res.final_state = x;
  return res;
}

VectorField affine_field(Eigen::MatrixXd F, Eigen::VectorXd g) {
  if (F.rows() != F.cols() || F.rows() != g.size())
    throw std::invalid_argument(fmt::format("affine_field: expected F square n x n and g of size n, got {}x{} and {}",
                                            F.rows(), F.cols(), g.size()));
  return [F = std::move(F), g = std::move(g)](const Eigen::VectorXd& x) -> Eigen::VectorXd { return F * x + g; };
}

TimedVectorField error_dynamics_field(Eigen::MatrixXd A, Eigen::MatrixXd B, std::vector<Eigen::Index> tracked,
                                      Eigen::VectorXd x_star, std::function<Eigen::VectorXd(double)> w,
                                      VectorField free_rate) {
  const auto k = static_cast<Eigen::Index>(tracked.size());
  if (A.rows() != k || A.cols() != k)
    throw std::invalid_argument(fmt::format("error_dynamics_field: A must be {0}x{0} (tracked size), got {1}x{2}", k,
                                            A.rows(), A.cols()));
  if (B.rows() != k) throw std::invalid_argument("error_dynamics_field: B must have as many rows as tracked");
  for (auto i : tracked)
    if (i < 0 || i >= x_star.size()) throw std::invalid_argument("error_dynamics_field: tracked index out of range");
  return [A = std::move(A), B = std::move(B), tracked = std::move(tracked), x_star = std::move(x_star),
          w = std::move(w), free_rate = std::move(free_rate)](double t, const Eigen::VectorXd& x) -> Eigen::VectorXd {
    Eigen::VectorXd dx = free_rate ? free_rate(x) : Eigen::VectorXd::Zero(x.size());
    const auto kk = static_cast<Eigen::Index>(tracked.size());
    Eigen::VectorXd e(kk);
    for (Eigen::Index a = 0; a < kk; ++a) e(a) = x(tracked[static_cast<std::size_t>(a)]) - x_star(tracked[static_cast<std::size_t>(a)]);
    Eigen::VectorXd de = A * e;
    if (w && B.cols() > 0) de += B * w(t);
    for (Eigen::Index a = 0; a < kk; ++a) dx(tracked[static_cast<std::size_t>(a)]) = de(a);
    return dx;
  };
}

VectorField closed_loop(Plant plant, Controller controller, Eigen::VectorXd r) {
  if (!plant || !controller) throw std::invalid_argument("closed_loop: plant and controller must be set");
  return [plant = std::move(plant), controller = std::move(controller), r = std::move(r)](const Eigen::VectorXd& x) {
    return plant(x, controller(x, r));
  };
}

}  // namespace switchyard::reach
