#pragma once
// Searching R^ij: the grid of reference pairs, the seed the grid may miss, and a box grown face
// by face while the box test proves it. analyse_pair (pair_analysis.cpp) runs these steps and
// turns what they find into a result. docs/reach.md, "R^ij".

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/pair_analysis.hpp>

#include "box_scan.hpp"
#include "pair_table.hpp"

namespace switchyard::reach::detail {

/// One pair's search: its inputs and what the steps share.
struct PairSearch {
  const SetpointMode& from;
  const SetpointMode& to;
  const ModeTube& tube;
  const PairTable& T;
  double horizon;
  Eigen::Index mi, mj, dims;
  Eigen::VectorXd full_lo, full_hi;  ///< R_i × R_j (closed inside), stacked (r_i, r_j)
  Eigen::VectorXd glo, ghi;          ///< the same with unbounded coordinates capped
  double unbounded_cap;
  XProgress x_progress;              ///< X_i as the box scans found it
  /// The entry sample of the last box proven by box_proven: grow only tests boxes that contain
  /// the last proven one, and a box that contains another cannot enter before it (its rows hold
  /// at a sample only if they hold for the smaller box), so the scans start there.
  std::size_t proven_entry = 0;

  RefBox box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const {
    return RefBox{lo.head(mi), hi.head(mi), lo.tail(mj), hi.tail(mj)};
  }
  /// scan_box of [lo, hi] from proven_entry (inside RoundUpward).
  BoxScan scan(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    return scan_box(T, box(lo, hi), horizon, &x_progress, proven_entry);
  }
};

/// Whether the box [lo, hi] is proven consistent (scan_box, upward); proven_entry follows it.
bool box_proven(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

/// The points per axis of the grid over the capped box, and the grid's size (N^dims ≤ budget).
struct GridSize {
  int per_axis = 2;
  std::size_t total = 1;
};
GridSize grid_size(const PairSearch& ps, const PairOptions& options);

/// The grid pairs proven consistent (scan_point's `entered`), in grid order.
std::vector<Eigen::VectorXd> consistent_grid_points(const PairSearch& ps, const GridSize& g);

/// A seed the grid may miss: r_i placing the equilibrium at the centre of S_j(r_j) (least squares
/// over the tracked coordinates that S_j bounds), r_j at the centre of the capped R_j; none when
/// S_j has no bounded coordinate the mode tracks.
std::optional<Eigen::VectorXd> equilibrium_seed(const PairSearch& ps);

/// Grows the proven box [lo, hi] outward (towards R_i × R_j, to infinity on an unbounded side),
/// keeping it proven consistent, by rules that treat every face alike: the box found does not
/// depend on the order of the reference coordinates (box_growth.cpp).
void grow_box(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi);

/// What bounds the faces of a proven box from outside: per face not on a side of R_i × R_j,
/// whether the reference pair just beyond it (the face moved out by 1e-6 of its coordinate's
/// capped width, or of its position when larger; the other coordinates at the box's centre, so
/// that every larger box contains it) is proven NotConsistent by the per-point decision.
struct FaceWitnesses {
  int faces = 0;      ///< faces not on a side of R_i × R_j (nor at infinity)
  int witnessed = 0;  ///< of those, faces with a witness just beyond them
  /// Maximal (up to 1e-6 of each width): no face of a box containing it can move beyond that.
  bool maximal() const { return witnessed == faces; }
};
FaceWitnesses face_witnesses(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
/// The words for a reason text: "maximal: ..." only when proven so, else "the largest found".
std::string describe_faces(const FaceWitnesses& w);

}  // namespace switchyard::reach::detail
