// The magnitude limit on a mode's numbers (validate, setpoint_mode.hpp): every finite number is
// at most kMaxMagnitude in absolute value, so that the products and sums of a tube and a pair
// analysis (a few dozen operations deep) cannot overflow to infinity.

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "internal.hpp"

namespace switchyard::reach::detail {

namespace {

template <class Derived>
void check(const SetpointMode& mode, const Eigen::DenseBase<Derived>& x, const std::string& what) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double v = x.derived().reshaped()(i);
    if (std::isfinite(v) && std::abs(v) > kMaxMagnitude) {
      throw std::invalid_argument(fmt::format("mode '{}': {} has the number {:.6g}; finite numbers must be at most {:.0e} in "
                                              "absolute value (rescale the units)",
                                              mode.name, what, v, kMaxMagnitude));
    }
  }
}

void check_block(const SetpointMode& mode, const ProductSet::Block& block, const std::string& what) {
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          check(mode, s.lower(), what);
          check(mode, s.upper(), what);
        } else if constexpr (std::is_same_v<T, Ball>) {
          check(mode, s.center(), what);
          check(mode, Eigen::Matrix<double, 1, 1>::Constant(s.radius()), what);
        } else if constexpr (std::is_same_v<T, Zonotope>) {
          check(mode, s.center(), what);
          check(mode, s.generators(), what);
        } else {
          check(mode, s.A(), what);
          check(mode, s.b(), what);
        }
      },
      block);
}

}  // namespace

void check_magnitudes(const SetpointMode& mode) {
  check(mode, mode.references.lower(), "references.lower");
  check(mode, mode.references.upper(), "references.upper");
  check(mode, mode.equilibrium_offset, "equilibrium.offset");
  check(mode, mode.equilibrium_map, "equilibrium.map");
  check(mode, mode.initial_shift, "initial.shift");
  check(mode, mode.dynamics.A, "dynamics.A");
  check(mode, mode.dynamics.B, "dynamics.B");
  for (std::size_t q = 0; q < mode.dynamics.disturbance.size(); ++q) {
    const Zonotope& w = mode.dynamics.disturbance[q].set;
    const std::string what = fmt::format("dynamics.disturbance[{}]", q);
    check(mode, w.center(), what);
    check(mode, w.generators(), what);
  }
  for (std::size_t b = 0; b < mode.initial_base.blocks().size(); ++b)
    check_block(mode, mode.initial_base.blocks()[b].set, fmt::format("initial.block[{}]", b));
  for (std::size_t b = 0; b < mode.constraints.blocks().size(); ++b)
    check_block(mode, mode.constraints.blocks()[b].set, fmt::format("constraints.block[{}]", b));
}

}  // namespace switchyard::reach::detail
