#pragma once
// A parallel grid sweep over (r_i, r_j) running the full per-point consistency test (oneTBB),
// with a progress bar on a terminal and CSV / JSON writers. The command line that drives it
// belongs to the graph module; this is the function.

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/cancelled.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::reach {

struct SweepOptions {
  /// Points per reference axis: from axes first, then to axes (one entry applies to all).
  std::vector<int> points = {11};
  /// The swept boxes (default: the modes' reference boxes, unbounded sides capped at ±cap).
  std::optional<Box> from_box;
  std::optional<Box> to_box;
  double unbounded_cap = 100.0;
  /// Explicit grid values per axis (from axes, then to axes; each non-empty, inside its
  /// reference set): when given, they replace `points` and the boxes.
  std::vector<std::vector<double>> axes;
  double horizon = std::numeric_limits<double>::infinity();
  /// Look for NotConsistent proofs (equilibrium witness) where the tube did not decide.
  bool witnesses = true;
  /// Keep every point's verdict and entry bounds (false: only the tallies, for benchmarks).
  bool keep_points = true;
  /// Progress bar on stderr, only when stderr is a terminal.
  bool progress = true;
  /// Threads (0: oneTBB's default).
  int threads = 0;
  /// Checked before each block of points (may be null): once set, sweep throws Cancelled
  /// (cancelled.hpp) after the running blocks finish.
  const std::atomic<bool>* cancel = nullptr;
};

struct SweepResult {
  std::string from_mode, to_mode;
  /// Grid values per axis (from axes, then to axes).
  std::vector<std::vector<double>> axes;
  std::size_t total = 0;
  std::size_t consistent = 0, not_consistent = 0, unknown = 0;
  /// When keep_points: per point in row-major order over the axes (last axis fastest):
  /// the verdict and [entry_lower, entry_upper] (rounded outward to float).
  std::vector<Consistency> verdict;
  std::vector<float> entry_lower, entry_upper;
  double seconds = 0.0;
  double tests_per_second() const { return seconds > 0 ? static_cast<double>(total) / seconds : 0.0; }
  /// The reference pair of point `index`. Precondition: r_from and r_to are already sized
  /// to the two modes' reference dimensions (their sizes say where the from axes end).
  void point(std::size_t index, Eigen::VectorXd& r_from, Eigen::VectorXd& r_to) const;
};

/// The window that `switchyard sweep`, `switchyard plot --what sweep` and Python's sweep grid:
/// an unbounded side of R is cut at ±extent (one unbounded side: 2 extent from the bounded
/// one), and an open R is moved inside by a millionth of each width. A closed box.
Box sweep_window(const Box& references, double extent);

/// Preconditions: as consistent_switch (same state space, tube of `from`), points >= 1 each.
SweepResult sweep(const SetpointMode& from, const SetpointMode& to, const ModeTube& from_tube,
                  const SweepOptions& options = {});

/// CSV: header `r_from_0,...,r_to_0,...,verdict,entry_lower,entry_upper`, one line per point.
void write_csv(std::ostream& out, const SweepResult& result);
/// JSON: {"from":..., "to":..., "axes":[[...]], "counts":{...}, "seconds":..., "points":[[r..., verdict, lo, hi], ...]}.
void write_json(std::ostream& out, const SweepResult& result);

}  // namespace switchyard::reach
