#pragma once
// Switches that turn the pair engine's fast paths off, so that tests can run the general path
// beside each and check the two agree bit for bit (tests/graph/test_fast_paths.cpp). Every switch
// is on in production; none changes a result, only how it is found.

namespace switchyard::reach::detail {

struct FastPaths {
  /// The grid of analyse_pair tests its points with EntryScanner (tube terms once per r_i);
  /// off: scan_point for every point.
  bool entry_scanner = true;
  /// Scans pass whole blocks of samples in which a row provably fails everywhere
  /// (DirectionRows::blocks); off: every sample is evaluated.
  bool block_skipping = true;
  /// analyse_pair skips the grid when box_may_enter shows no point of the box can enter;
  /// off: the grid and the seed always run.
  bool box_prefilter = true;
  /// The grid skips points whose equilibrium provably never enters S_j (PairTable::eq_fast);
  /// off: every point is scanned.
  bool equilibrium_filter = true;
};

/// The switches of the calling thread (all on unless a test turned some off).
FastPaths& fast_paths();

/// Sets the calling thread's switches for a scope and restores them after.
class FastPathsScope {
 public:
  explicit FastPathsScope(const FastPaths& p) : saved_(fast_paths()) { fast_paths() = p; }
  ~FastPathsScope() { fast_paths() = saved_; }
  FastPathsScope(const FastPathsScope&) = delete;
  FastPathsScope& operator=(const FastPathsScope&) = delete;

 private:
  FastPaths saved_;
};

}  // namespace switchyard::reach::detail
