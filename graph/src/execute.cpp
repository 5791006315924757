#include <switchyard/graph/execute.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include <switchyard/graph/guard_export.hpp>
#include <switchyard/sets/containment.hpp>
#include <switchyard/supervisor/supervisor.hpp>

namespace switchyard::graph {

Eigen::VectorXd sample_initial_state(const reach::SetpointMode& m, const Eigen::VectorXd& r, std::mt19937_64* rng) {
  Eigen::VectorXd x = m.equilibrium(r);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& e : m.initial_base.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    Eigen::VectorXd p(d);
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, switchyard::Box>) {
            for (Eigen::Index i = 0; i < d; ++i) {
              double lo = s.lower()(i), hi = s.upper()(i);
              if (!std::isfinite(lo)) lo = std::isfinite(hi) ? hi - 1.0 : -1.0;
              if (!std::isfinite(hi)) hi = lo + 2.0;
              const double c = (lo + hi) / 2, h = (hi - lo) / 2 * 0.98;
              p(i) = c + (rng ? u(*rng) * h : 0.0);
            }
          } else if constexpr (std::is_same_v<T, switchyard::Ball>) {
            Eigen::VectorXd dir = Eigen::VectorXd::Zero(d);
            if (rng) {
              do {
                for (Eigen::Index i = 0; i < d; ++i) dir(i) = u(*rng);
              } while (dir.norm() > 1.0);
            }
            p = s.center() + 0.98 * s.radius() * dir;
          } else if constexpr (std::is_same_v<T, switchyard::Zonotope>) {
            Eigen::VectorXd xi = Eigen::VectorXd::Zero(s.num_generators());
            if (rng) {
              for (Eigen::Index i = 0; i < xi.size(); ++i) xi(i) = 0.98 * u(*rng);
            }
            p = s.center() + s.generators() * xi;
          } else {
            throw std::invalid_argument("sample_initial_state: H-polytope blocks are not sampled");
          }
        },
        e.set);
    for (Eigen::Index i = 0; i < d; ++i) x(e.coords[static_cast<std::size_t>(i)]) = p(i);
  }
  const Eigen::VectorXd shifted = x + m.initial_shift * r;
  for (const auto& e : m.initial_base.blocks()) {
    for (auto c : e.coords) x(c) = shifted(c);
  }
  return x;
}


bool in_initial_set(const reach::SetpointMode& mode, const Eigen::VectorXd& r, const Eigen::VectorXd& x) {
  const Eigen::VectorXd base_point = x - mode.initial_shift * r;
  return switchyard::contains(mode.initial_base, base_point).verdict == Verdict::Contained;
}

bool in_constraints(const reach::SetpointMode& mode, const Eigen::VectorXd& x) {
  return switchyard::contains(mode.constraints, x).verdict != Verdict::NotContained;
}

std::vector<reach::Stage> plan_stages(const ModeLibrary& lib, const Plan& plan, const ExecuteOptions& options) {
  for (const PlanStep& step : plan.steps)
    if (step.mode >= lib.modes.size()) throw std::invalid_argument("plan_stages: plan does not belong to this library");
  // The switching decisions and the constraint checks are the on-line supervisor's, on the
  // plan's guard table (docs/supervisor.md): what runs here is what would run on the target.
  const auto sup = std::make_shared<const supervisor::Supervisor>(guard_table(lib.modes, plan));
  std::vector<reach::Stage> stages;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& step = plan.steps[k];
    const reach::SetpointMode* mode = &lib.modes[step.mode];
    std::function<Eigen::VectorXd(double)> w;
    if (options.disturbance) {
      auto d = options.disturbance;
      w = [d, k](double t) { return d(k, t); };
    }
    reach::Stage s;
    s.mode = mode->name;
    s.timed_field = reach::error_dynamics_field(mode->dynamics.A, mode->dynamics.B, mode->tracked, mode->equilibrium(step.reference),
                                                w, options.free_rate);
    // X_i is left only when the supervisor proves the state outside (within rounding of the
    // boundary counts as in, as in_constraints).
    const std::uint32_t mode_index = step.mode;
    s.constraint = [sup, mode_index](const Eigen::VectorXd& x) {
      return sup->constraint_membership(mode_index, {x.data(), static_cast<std::size_t>(x.size())}) !=
             supervisor::Membership::Outside;
    };
    if (k + 1 < plan.steps.size()) {
      s.enter_next = [sup, k](const Eigen::VectorXd& x) {
        return sup->check_plan_switch(k, supervisor::SwitchRule::FirstEntry, 0.0,
                                      {x.data(), static_cast<std::size_t>(x.size())}) == supervisor::Refusal::None;
      };
      s.max_duration = plan.switches.at(k).entry_upper + options.slack;
    }
    stages.push_back(std::move(s));
  }
  return stages;
}

reach::SimulationResult execute_plan(const ModeLibrary& lib, const Plan& plan, const Eigen::VectorXd& x0,
                                     const ExecuteOptions& options) {
  return reach::simulate(plan_stages(lib, plan, options), x0, options.simulation);
}

// The default start: each block of S_i(r) at 90 % of its extent from its centre in the
// direction of its last coordinate (+), a stated point of S_i that is not the equilibrium
// (the centre, used when a block is an H-polytope or the point is not proven inside).
Eigen::VectorXd default_start_state(const reach::SetpointMode& m, const Eigen::VectorXd& r) {
  const Eigen::VectorXd centre = sample_initial_state(m, r, nullptr);
  Eigen::VectorXd x = centre;
  for (const auto& b : m.initial_base.blocks()) {
    const Eigen::Index c = b.coords.back();
    const auto l = static_cast<Eigen::Index>(b.coords.size()) - 1;
    double reach = 0.0;
    if (const auto* box = std::get_if<Box>(&b.set)) {
      if (std::isfinite(box->upper()(l)) && std::isfinite(box->lower()(l))) reach = 0.5 * (box->upper()(l) - box->lower()(l));
    } else if (const auto* ball = std::get_if<Ball>(&b.set)) {
      reach = ball->radius();
    } else if (const auto* z = std::get_if<Zonotope>(&b.set)) {
      reach = z->generators().row(l).cwiseAbs().sum();
    }
    x(c) += 0.9 * reach;
  }
  return in_initial_set(m, r, x) ? x : centre;
}

}  // namespace switchyard::graph
