#pragma once
// Scanning a table at one reference pair (r_i, r_j): the entry sample, where X_i fails, the first
// sample not proven disjoint from S_j. docs/reach.md, "The layers".

#include <cstddef>
#include <vector>

#include "pair_table.hpp"
#include "row_eval.hpp"

namespace switchyard::reach::detail {

/// The result of the per-point scan.
struct PointScan {
  bool entered = false;        // found t* = times[entry_sample]
  std::size_t entry_sample = 0;
  std::size_t first_possible = 0;  // first segment not proven disjoint from S_j
  bool x_failed = false;           // X_i could not be shown on segment x_fail_segment
  std::size_t x_fail_segment = 0;
  bool horizon_reached = false;
};

/// What a scan may skip (the grid of analyse_pair asks for `entered` only).
struct ScanOptions {
  /// first_x_failure(t, r_i), computed before (the X_i rows do not involve r_j: one value
  /// serves every r_j of a grid); null: the scan checks the X_i rows itself.
  const std::size_t* x_fail = nullptr;
  /// Compute PointScan::first_possible (a pass over the S_j rows up to the entry).
  bool first_possible = true;
};

/// Scans the table for one pair (r_i, r_j) up to the given horizon (seconds). Must be called
/// with the rounding mode upward (RoundUpward guard), for speed in sweeps.
PointScan scan_point(const PairTable& t, const double* ri, const double* rj, double horizon,
                     const ScanOptions& options = {});

/// The first segment of the table on which X_i is not shown for r_i (t.samples − 1 when it is
/// shown on all of them), as scan_point finds it. Upward rounding, as scan_point.
/// Segments before `from_segment` are taken as shown (XRows::whole, for r_i in the reference box).
std::size_t first_x_failure(const PairTable& t, const double* ri, std::size_t from_segment = 0);

/// scan_point's `entered` for many r_j at one r_i (the grid of analyse_pair), with the same
/// arithmetic and so the same answers: the tube terms of the entry rows at r_i are computed once
/// per sample (tube_upper) and serve every r_j. Upward rounding, as scan_point.
class EntryScanner {
 public:
  /// The per-sample terms live in storage kept by the thread between scanners (thousands of
  /// samples times the rows, which would cost more to allocate and zero per pair than to
  /// scan), so a thread holds one EntryScanner at a time (std::logic_error otherwise).
  explicit EntryScanner(const PairTable& t);
  ~EntryScanner();
  EntryScanner(const EntryScanner&) = delete;
  EntryScanner& operator=(const EntryScanner&) = delete;
  /// Starts a new r_i (size mi), for which X_i is shown on segments [0, x_fail).
  void reset(const double* ri, std::size_t x_fail);
  /// Whether the pair (r_i, rj) enters S_j by the horizon (scan_point(...).entered).
  bool entered(const double* rj, double horizon);

 private:
  void fill_to(std::size_t s);         // tube terms of samples [0, s]
  void fill_blocks_to(std::size_t k);  // their lower bounds over blocks [0, k]
  bool enters_at(std::size_t s, double horizon) const;
  const PairTable& t_;
  FailingBlocks blocks_;
  std::vector<double> f_;          // r_i's terms [r_i | |r_i − r0|]
  std::vector<double> g_;          // r_j's terms [r_j | |r_j|]
  std::vector<double>& tube_;      // [s * n_in + q]: tube_upper of row q at sample s
  std::vector<double>& block_low_; // [k * n_in + q]: FailingBlocks::tube_lower of row q over block k
  std::vector<double> target_;    // per row q: target_upper at the current r_j
  std::size_t filled_ = 0, blocks_filled_ = 0, x_fail_ = 0;
  std::size_t hint_ = static_cast<std::size_t>(-1);  // the last entry sample found
  Eigen::Index first_in_ = 0;
};

/// The linear rows of the equilibrium witness (PairTable::eq_fast) at a point, upward: the pair
/// never enters when x*(r_i) lies in S_i(r_i) (every row of eq_in) and outside the closure of
/// S_j(r_j) (some row of eq_out), for then, with w ≡ 0 admissible, the equilibrium's trajectory
/// stays there. The r_i parts are computed once per r_i (reset) for many r_j.
class EquilibriumRows {
 public:
  /// Precondition: t.eq_fast.
  explicit EquilibriumRows(const PairTable& t) : t_(t) {}
  void reset(const double* ri);
  bool never_enters(const double* rj);

 private:
  const PairTable& t_;
  std::vector<double> f_, g_, out_part_;
  bool inside_ = false;
  Eigen::Index first_out_ = 0;
};

}  // namespace switchyard::reach::detail
