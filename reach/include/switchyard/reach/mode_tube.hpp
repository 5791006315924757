#pragma once
// The reach tube of one mode, computed once and reused for every reference and every target:
// for t in [t_k, t_{k+1}], x(t) ∈ segment[k] ⊕ {segment_map[k] · r} for every x0 ∈ S_i(r) and
// every r ∈ R_i (over-approximation, sound in exact arithmetic).

#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach {

struct TubeOptions {
  double step = 0.05;      ///< sample spacing δ (seconds)
  double horizon = 200.0;  ///< stop at this time at the latest
  int max_order = 10;      ///< generators ≤ max_order · k after reduction
};

/// Sample k covers [times[k], times[k+1]]. point[k] is the set at times[k]; segment[k] encloses
/// every state on the interval. Free coordinates are not represented (the sets live on the
/// tracked coordinates in the order of mode.tracked); the reference enters through the maps.
/// The exact content (which parts are in error or state coordinates) is documented in
/// mode_tube.cpp / docs/reach.md by the reach module.
struct ModeTube {
  std::vector<double> times;
  std::vector<Zonotope> point;
  std::vector<Eigen::MatrixXd> point_map;
  std::vector<Zonotope> segment;
  std::vector<Eigen::MatrixXd> segment_map;
};

ModeTube mode_tube(const SetpointMode& mode, const TubeOptions& options = {});

}  // namespace switchyard::reach
