// Limits of a tube computation (tube_limits.hpp).

#include <switchyard/reach/tube_limits.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace switchyard::reach {

namespace {

double norm_inf(const Eigen::MatrixXd& A) { return A.cwiseAbs().rowwise().sum().maxCoeff(); }

}  // namespace

TubeCost tube_cost(const SetpointMode& mode, const TubeOptions& o) {
  TubeCost c;
  const double k = static_cast<double>(mode.tracked.size());
  c.samples = std::ceil(o.horizon / o.step) + 1.0;
  c.step_norm = norm_inf(mode.dynamics.A) * o.step;
  c.bytes = c.samples * (3.0 * k * k + 3.0 * k) * 8.0;
  c.operations = c.samples * k * k * k * (1.0 + o.max_order);
  return c;
}

void check_tube_limits(const SetpointMode& mode, const TubeOptions& o, const TubeLimits& limits) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(fmt::format("mode '{}': {}", mode.name, what)); };
  if (!(o.step > 0) || !std::isfinite(o.step)) fail(fmt::format("the step must be a finite number > 0, found {}", o.step));
  if (!(o.horizon > 0) || !std::isfinite(o.horizon)) fail(fmt::format("the horizon must be a finite number > 0, found {}", o.horizon));
  if (o.max_order < 2) fail(fmt::format("max_order must be at least 2, found {}", o.max_order));
  if (o.ball_generators < 2) fail(fmt::format("ball_generators must be at least 2, found {}", o.ball_generators));
  const TubeCost c = tube_cost(mode, o);
  if (!(c.samples <= limits.max_samples)) {
    fail(fmt::format("horizon / step = {:.6g} / {:.6g} gives {:.4g} samples, more than the limit {:.4g}: use a step of at least {:.6g} "
                     "or a shorter horizon",
                     o.horizon, o.step, c.samples, limits.max_samples, o.horizon / (limits.max_samples - 1.0)));
  }
  if (!(c.step_norm <= limits.max_step_norm)) {
    fail(fmt::format("||A||_inf * step = {:.6g} * {:.6g} = {:.4g} is more than the limit {:.4g}: the enclosure between samples "
                     "would be too coarse; use a step of at most {:.6g}",
                     c.step_norm / o.step, o.step, c.step_norm, limits.max_step_norm, limits.max_step_norm * o.step / c.step_norm));
  }
  if (!(c.bytes <= limits.max_bytes)) {
    fail(fmt::format("the tube would take about {:.3g} GiB ({} tracked coordinates, {:.4g} samples), more than the limit {:.3g} "
                     "GiB: use a larger step or a shorter horizon",
                     c.bytes / 1073741824.0, mode.tracked.size(), c.samples, limits.max_bytes / 1073741824.0));
  }
  if (!(c.operations <= limits.max_operations)) {
    fail(fmt::format("the tube would take about {:.3g} operations ({} tracked coordinates, {:.4g} samples, max_order {}), more "
                     "than the limit {:.3g}: use a larger step, a shorter horizon or a lower max_order",
                     c.operations, mode.tracked.size(), c.samples, o.max_order, limits.max_operations));
  }
}

}  // namespace switchyard::reach
