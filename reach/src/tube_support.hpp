#pragma once
// Upper bounds of linear functions a · x_T over a mode's tube, with the initial set's balls kept
// exact (internal to reach; used by the Assumption 1 proof).
//
// The tube's own sets (mode_tube.hpp) over-approximate a ball of S_i above 2-D by its box,
// which costs up to √d in a diagonal direction. A face of X_i only needs the support of the
// tube in the face's normal a, and the support of a linear image of a ball is exact:
//   h_{Φ B(c, ρ)}(a) = a · Φ c + ρ ‖Φᵀ a‖.
// With x_T(t) = co + Φ(t) (Y0 + S (r − r0)) + E (r − r0) + V(t) (mode_tube.hpp), the support is
//   a · co + h_{Y0}(Φᵀ a) + h_{R − r0}(Eᵀ a + Sᵀ Φᵀ a) + h_{V(t)}(a),
// a convex function of u = Φᵀ a. Over a segment, Φ(t) ∈ (1 − s) Φ_k + s Φ_{k+1} ± extra, so u
// is affine in s up to the same perturbation, and the maximum over s ∈ [0, 1] of a convex
// function of it sits at s = 0 or s = 1: the segment bound is the larger of the two end
// bounds, each with u widened by extraᵀ |a|. Everything is evaluated in outward-rounded interval
// arithmetic, so the bound holds in exact arithmetic.
//
// The part that does not depend on the reference box is tabulated once per segment, face and
// end (SupportTable); a reference box then costs m products per entry, so that the search for
// the largest proven box of references does not recompute the tube's supports.

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::reach::detail {

/// Y0 = base_T − offset_T + S r0 (the initial error set at the reference origin) exactly: a
/// shift, the coordinate ranges of Box blocks, the balls and the zonotopes of the base set.
struct ExactInitialSet {
  struct BallPart {
    std::vector<Eigen::Index> pos;  ///< positions in the tracked list
    Eigen::VectorXd center;
    double radius = 0.0;
  };
  struct ZonotopePart {
    std::vector<Eigen::Index> pos;
    Eigen::VectorXd center;
    Eigen::MatrixXd generators;
  };
  std::vector<Interval> shift;   ///< k: −offset_T + S r0, plus each Box block's range on its coordinates
  std::vector<BallPart> balls;
  std::vector<ZonotopePart> zonotopes;
};

/// Preconditions: tube = mode_tube(mode, ...). Throws std::invalid_argument when the base set is
/// unbounded on a tracked coordinate or has an HPolytope block (as mode_tube does).
ExactInitialSet exact_initial_set(const SetpointMode& mode, const ModeTube& tube);

/// For every segment [t_s, t_s+1] of the tube, every normal a_f (k entries, tracked
/// coordinates) and both ends e of the segment: an upper bound `fixed` of everything but the
/// reference part, and the interval vector w (m) with a · x_T ≤ fixed + sup w · (r − r0).
class SupportTable {
 public:
  SupportTable(const ModeTube& tube, const ExactInitialSet& y0, std::vector<Eigen::VectorXd> normals);
  std::size_t segments() const { return segments_; }
  std::size_t faces() const { return faces_; }
  /// An upper bound of a_f · x_T over segment s for every r in refs (+infinity when refs is
  /// unbounded on a coordinate that the bound depends on).
  double upper(std::size_t segment, std::size_t face, const Box& refs) const;

 private:
  std::size_t segments_ = 0, faces_ = 0;
  Eigen::Index m_ = 0;
  Eigen::VectorXd r0_;
  std::vector<double> fixed_;  ///< (segment, face, end)
  std::vector<Interval> w_;    ///< (segment, face, end, j)
};

}  // namespace switchyard::reach::detail
