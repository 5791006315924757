#pragma once
// Per-pair precomputation: the consistency condition of (from, to) as linear inequalities in
// (r_i, r_j) at every sample time (docs/reach.md, "From containment to linear inequalities").

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::reach::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A block of linear conditions, one row each:
///   upper( α·r_i + d_i·|r_i| + β·r_j + d_j·|r_j| )  <=  rhs   (< when strict)
/// with coefficients laid out as [α (mi) | d_i (mi) | β (mj) | d_j (mj)] (d ≥ 0), evaluated
/// with upward rounding, so a row that holds in floating point holds in exact arithmetic.
// Row q holds when  α·r_i + d_i·|r_i − o| + β·r_j + d_j·|r_j| <= rhs  (strict where marked),
// coef = [α, d_i, β, d_j], o = ri_origin (zeros when empty): the tube's maps act on r_i − r0,
// and their rounding and segment allowances grow with |r_i − r0|, not |r_i|.
struct LinearRows {
  Eigen::Index mi = 0, mj = 0;
  Eigen::VectorXd ri_origin;
  RowMatrix coef;
  Eigen::VectorXd rhs;
  std::vector<char> strict;
  Eigen::Index rows() const { return rhs.size(); }
};

/// The tube's sets in one direction a, at every sample (its point sets Z(t_s), or its segment
/// sets), as a bound affine in r_i plus an absolute term: for every x in the set at sample s,
///   a·x  <=  α_s·r_i + d_s·|r_i − r0| + κ_s      (exact arithmetic; r0 = the tube's origin)
/// with coef = [α_s (mi) | d_s (mi) | κ_s] per sample. It does not depend on any target: the
/// rows of every target in direction a read it (built once per tube and direction).
struct DirectionRows {
  static constexpr std::size_t kBlock = 32;
  Eigen::Index mi = 0;
  std::vector<double> coef;
  /// Per block of kBlock samples (samples [k kBlock, (k+1) kBlock), the last one shorter):
  /// [min α (mi) | max α (mi) | min d (mi) | min κ] over the block, so that a scan can pass a
  /// whole block in which a row provably fails (summarize() fills it from coef; only the rows
  /// of point sets, the entry rows, have it).
  std::vector<double> blocks;
  Eigen::Index stride() const { return 2 * mi + 1; }
  const double* at(std::size_t s) const { return coef.data() + static_cast<Eigen::Index>(s) * stride(); }
  const double* block(std::size_t k) const { return blocks.data() + k * static_cast<std::size_t>(3 * mi + 1); }
  void summarize();
};

/// A block of conditions per sample, the same target rows at every sample s:
///   row q at s holds when  upper( α·r_i + d·|r_i − r0| + κ  +  β_q·r_j + d_q·|r_j| ) <= b_q
/// (< when strict), [α | d | κ] from the tube's direction rows of q at s (DirectionRows), and
/// [β_q | d_q], b_q from the target (S_j's rows: its shift and bound), evaluated with upward
/// rounding, so a row that holds in floating point holds in exact arithmetic. A table of a
/// pair is then a list of references to the tube's direction rows and a few numbers per row,
/// instead of K copies of every row.
struct SampledRows {
  Eigen::Index mi = 0, mj = 0;
  Eigen::VectorXd ri_origin;                               ///< r0 (zeros when the tube has none)
  std::vector<std::shared_ptr<const DirectionRows>> dirs;  ///< per row q
  RowMatrix target;                                        ///< per row q: [β_q (mj) | d_q (mj)]
  Eigen::VectorXd b;
  std::vector<char> strict;
  Eigen::Index rows() const { return b.size(); }
  const double* tube(std::size_t s, Eigen::Index q) const { return dirs[static_cast<std::size_t>(q)]->at(s); }
  const double* target_row(Eigen::Index q) const { return target.data() + q * target.cols(); }
};

/// first_x_failure per r_i for one set of X_i rows (a cache: logically const). Thread-safe.
class XFailureCache {
 public:
  std::optional<std::size_t> find(const double* ri, Eigen::Index mi) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = known_.find(std::vector<double>(ri, ri + mi));
    if (it == known_.end()) return std::nullopt;
    return it->second;
  }
  void insert(const double* ri, Eigen::Index mi, std::size_t segment) const {
    std::lock_guard<std::mutex> lock(mutex_);
    known_.emplace(std::vector<double>(ri, ri + mi), segment);
  }

 private:
  mutable std::mutex mutex_;
  mutable std::map<std::vector<double>, std::size_t> known_;
};

/// A table's X_i rows (segment k: rows [k * n_x, (k+1) * n_x)) and where the tube leaves X_i
/// for the r_i values met so far. They do not depend on the target: the tube's tables of the
/// same `from` and mj share one (a split table, whose tube is its own, has its own).
struct XRows {
  LinearRows rows;
  XFailureCache failures;
  /// Segments [0, whole) on which X_i is shown for the whole reference box of `from` (upward,
  /// as a box scan shows it): then it holds there for every r_i of that box, so scans of boxes
  /// and points inside it start at `whole`. Set once, by the first pair analysis that uses it.
  mutable std::once_flag whole_once;
  mutable std::size_t whole = 0;
};

/// A tube's sample times, shared by its tables (thousands of doubles: one copy for all of them).
class SampleTimes {
 public:
  SampleTimes() = default;  // none (an outer_table's)
  explicit SampleTimes(std::shared_ptr<const std::vector<double>> p) : p_(std::move(p)) {}
  double operator[](std::size_t s) const { return (*p_)[s]; }
  double back() const { return p_->back(); }
  std::size_t size() const { return p_ ? p_->size() : 0; }

 private:
  std::shared_ptr<const std::vector<double>> p_;
};

struct PairTable {
  Eigen::Index mi = 0, mj = 0;
  std::size_t samples = 0;  // K + 1
  SampleTimes times;
  // Entry at sample k: all rows of `in` hold at k and time_ok[k].
  Eigen::Index n_in = 0;
  SampledRows in;
  std::vector<char> time_ok;
  // X_i on segment k: all rows [k * n_x, (k+1) * n_x) of x->rows hold.
  Eigen::Index n_x = 0;
  std::shared_ptr<const XRows> x;  // (null in an outer_table: it has no per-sample rows)
  // Disjoint from the closure of S_j on segment k: some row of `out` holds at k.
  Eigen::Index n_out = 0;
  SampledRows out;
  bool structural_fail = false;
  std::string structural_reason;
  bool unsupported = false;
  std::string unsupported_reason;
  std::string target_approximation;
  // Fast equilibrium witness (docs/reach.md, "Verdicts"), valid when eq_fast (w = 0 admissible):
  // NotConsistent when every row of eq_in and some row of eq_out hold (upward evaluation).
  bool eq_fast = false;
  LinearRows eq_in;   // all hold => x*(r_i) ∈ S_i(r_i) (inner rows of S_i at the equilibrium)
  LinearRows eq_out;
  // Outer rows of S_j at one point (for witnesses): a·x_T + ar·r_j <= b, over from's tracked coords.
  std::vector<Eigen::VectorXd> out_a, out_ar;
  std::vector<double> out_b;
  // Outer rows of the closure of X_i (fixed): a·x_T <= b; one violated => outside X_i.
  std::vector<Eigen::VectorXd> xout_a;
  std::vector<double> xout_b;
  // The rows of `in` and of X_i (per segment) as the sets give them, for explanations
  // (explain.cpp): a·x_T + ar·r_j <= b over from's tracked coordinates (ar empty for X_i).
  std::vector<Eigen::VectorXd> in_a, in_ar, x_a;
  std::vector<double> in_b, x_b;
  // Built from the part of S_i outside S_j (outside_part); the rest entered at t = 0.
  bool split = false;
  std::string split_note;
};

/// A tube's sets along the coordinate axes, at every sample: what every target with
/// axis-aligned rows (boxes, the common case in large libraries) needs from the tube. Built once
/// per tube and shared by all its pairs, instead of rebuilding Z(t_k) and M(t_k) per pair.
/// Also the sets and maps themselves, for targets with other rows (polygons of balls).
struct AxisSamples {
  Eigen::MatrixXd point_hi, point_lo;  ///< k × K: support_upper(Z(t_s), ±e_m)
  Eigen::MatrixXd seg_hi, seg_lo;      ///< k × (K − 1): the same over segment s
  std::vector<MatrixEnclosure> point_map, seg_map;
  std::vector<Zonotope> point_sets, seg_sets;  ///< Z(t_s), and the enclosure of segment s
};

struct TubeCache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const PairTable>> tables;
  std::map<std::string, std::shared_ptr<const XRows>> x_rows;  // by fingerprint(from) | mj
  std::shared_ptr<const std::vector<double>> times;  // the tube's times, for its tables
  // The direction rows of the point sets (false) or segment sets (true) in a direction: every
  // target with a row in that direction (the faces of boxes, the 32-gons of equal balls) reads them.
  std::map<std::pair<bool, std::vector<double>>, std::shared_ptr<const DirectionRows>> directions;
  // Whether x*(r_i) lies in S_i for every r_i of a box [lo, hi] (equilibrium_witness_box).
  std::map<std::pair<std::string, std::vector<double>>, bool> equilibrium_in_base;
  // The tubes of split tables, by fingerprint(from) | the rest part's fingerprint (pair_table).
  std::map<std::string, std::shared_ptr<const ModeTube>> split_tubes;
  std::once_flag axis_once;
  std::unique_ptr<const AxisSamples> axis;

  /// The entry of `key` in `map` (one of the maps above), if any.
  template <class Map>
  std::optional<typename Map::mapped_type> find(const Map& map, const typename Map::key_type& key) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = map.find(key);
    if (it == map.end()) return std::nullopt;
    return it->second;
  }
  /// Stores value under key unless an entry is there; returns the entry kept.
  template <class Map>
  typename Map::mapped_type put(Map& map, typename Map::key_type key, typename Map::mapped_type value) {
    std::lock_guard<std::mutex> lock(mutex);
    return map.emplace(std::move(key), std::move(value)).first->second;
  }
  template <class Map>
  void erase(Map& map, const typename Map::key_type& key) {
    std::lock_guard<std::mutex> lock(mutex);
    map.erase(key);
  }
  /// find, else make() outside the lock and put: two threads may both make the value (the same
  /// one: every cached value is a function of its key), both get the first stored.
  template <class Map, class Make>
  typename Map::mapped_type find_or_make(Map& map, typename Map::key_type key, Make&& make) {
    if (auto known = find(map, key)) return *known;
    return put(map, std::move(key), make());
  }
};

/// A content fingerprint of a mode (cache keys): its name and every number a table depends on.
std::string fingerprint(const SetpointMode& m);
/// A content hash of a set (every number of every block).
std::uint64_t content_hash(const ProductSet& s);

/// The tube's AxisSamples (computed on first use; thread-safe).
const AxisSamples& axis_samples(const ModeTube& tube);

/// Builds (or fetches from the tube's cache) the table of (from, to). Thread-safe.
std::shared_ptr<const PairTable> pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube);

/// The table of (from, to) over the whole tube, not cached and without outside_part.
/// use_axis = false forces the general per-sample path even for axis-aligned rows (a test checks
/// that both paths give the same rows, bit for bit).
std::shared_ptr<const PairTable> build_pair_table(const SetpointMode& from, const SetpointMode& to,
                                                  const ModeTube& tube, bool use_axis);

/// Removes the table of (from, to) from the tube's cache (a graph build uses each once).
void drop_pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube);

/// Only what needs no tube samples: the structural and unsupported flags and the outer rows of
/// S_j (out_a, out_ar, out_b), for the quick rejections before the full table is built.
std::shared_ptr<const PairTable> outer_table(const SetpointMode& from, const SetpointMode& to);

}  // namespace switchyard::reach::detail
