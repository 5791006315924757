#pragma once
// The tube of a mode for one reference r, as sets of the tracked state: what a plot of the
// tube draws (switchyard plot --what tube, switchyard.plot.plot_tube).
#include <cstddef>

#include <Eigen/Core>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard::reach {

/// Encloses x_T(t_k) for every start in S_i(r): point_set(k) ⊕ {M (r − r0)} with the interval
/// matrix M = point_map(k); M's radius applied to |r − r0| becomes axis generators rounded up.
/// Coordinates: the tube's tracked ones, in their order. Preconditions (std::invalid_argument
/// otherwise): sample < tube.size(), r.size() == tube.m.
Zonotope state_set_at(const ModeTube& tube, std::size_t sample, const Eigen::VectorXd& r);

/// The same over the whole segment [t_k, t_{k+1}] (segment_set / segment_map); sample + 1 < tube.size().
Zonotope segment_set_at(const ModeTube& tube, std::size_t sample, const Eigen::VectorXd& r);

}  // namespace switchyard::reach
