#pragma once
#include <optional>
#include <string>

#include <switchyard/reach/pair_analysis.hpp>

#include "pair_table.hpp"
#include "point_scan.hpp"

namespace switchyard::reach::detail {
void check_pair_inputs(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const char* who);
void check_reference(const SetpointMode& mode, const Eigen::VectorXd& r, const char* who);
std::optional<std::string> equilibrium_witness(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                               const PairTable& table, const Eigen::VectorXd& ri,
                                               const Eigen::VectorXd& rj, Eigen::VectorXd& witness);
std::optional<std::string> equilibrium_witness_box(const SetpointMode& from, const SetpointMode& to,
                                                   const ModeTube& tube, const PairTable& table,
                                                   const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi,
                                                   const Eigen::VectorXd& rj_lo, const Eigen::VectorXd& rj_hi);
/// S_i(r_i) ⊆ X_i and S_i(r_i) ⊆ S_j(r_j) for every r_i, r_j of the boxes, proven from the
/// coordinate ranges of S_i (balls over the same coordinates compared as balls). False when
/// it cannot be shown (not a proof of the contrary).
bool initial_inside(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& ri_lo,
                    const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo, const Eigen::VectorXd& rj_hi);
/// When S_i(r_i) ⊆ X_i and S_i(r_i) \ S_j(r_j) lies, for every r_i, r_j of the boxes, in the
/// part of S_i beyond one fixed bound of one Box block of S_j (the other blocks containing
/// S_i): that part, as a base set (closed box). The states of S_i ∩ S_j have entered at t = 0,
/// so a tube from this part decides the pair. `note` says what was done.
std::optional<ProductSet> outside_part(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& ri_lo,
                                       const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo,
                                       const Eigen::VectorXd& rj_hi, std::string& note);
/// A NotConsistent proof for every (r_i, r_j) of the boxes: one base point y (the initial
/// state y + shift r_i), whose trajectory with w ≡ 0 (admissible) is outside X_i at a sample
/// t_k in [first_sample, first_sample + max_samples] and outside the closure of S_j on every
/// segment of [0, t_k]. Must be called in round-to-nearest mode (interval arithmetic).
inline constexpr std::size_t kExitScanSamples = 4000;  ///< samples scanned for an exit witness
struct ExitWitness {
  std::string reason;
  Eigen::VectorXd x0;  ///< the initial state at a representative r_i of the box
  std::size_t row = 0;   ///< the outer row of X_i (PairTable::xout_a) it violates ...
  double time = 0.0;     ///< ... at this sample time ...
  double excess = 0.0;   ///< ... by at least this much (a·x − b, rounded to nearest)
};
std::optional<ExitWitness> exit_witness_box(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                            const PairTable& table, const Eigen::VectorXd& ri_lo,
                                            const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo,
                                            const Eigen::VectorXd& rj_hi, std::size_t first_sample,
                                            std::size_t max_samples);
/// What the per-point decision works out beyond the verdict and the entry bounds:
/// consistent_switch and the NotProduct proof ask for everything, a sweep for less.
struct PointAsk {
  /// Before the scan: the table's linear rows of the equilibrium witness (PairTable::eq_fast,
  /// upward): NotConsistent without a scan when they show it.
  bool linear_equilibrium = false;
  /// When the tube does not enter: look for a witness (the equilibrium witness, and when
  /// exit_witness also the trajectory leaving X_i), else the verdict is Unknown.
  bool witnesses = true;
  bool exit_witness = true;
  bool reasons = true;  ///< ConsistencyResult::reason (and witness) filled
  /// initial_inside(from, to, ri, ri, rj, rj) when the caller knows it (a sweep whose sets do
  /// not move with the references decides it once).
  std::optional<bool> inside;
};

/// The one per-point decision of (3.3) at (ri, rj): structural and unsupported tables, S_i ⊆ S_j
/// at t* = 0, the table scan up to `horizon`, then the witnesses asked for.
ConsistencyResult decide(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                         const PairTable& table, const Eigen::VectorXd& ri, const Eigen::VectorXd& rj,
                         double horizon, const PointAsk& ask = {});
}  // namespace switchyard::reach::detail
