#pragma once
// The row order of every scan: the row that decided the last sample is tried first. Failures
// (and proven failures over a block) persist from one sample to the next, so that row usually
// decides the next one too; the answer does not depend on the order, only the work does.

#include <Eigen/Core>

namespace switchyard::reach::detail {

/// Whether holds(q) for every row q in [0, n). Tries `first` first, then the others in index
/// order; a row that fails becomes `first`. Preconditions: n == 0 or first < n; holds has no
/// side effects on the answer of another row.
template <class Holds>
bool all_rows_hold(Eigen::Index n, Eigen::Index& first, Holds&& holds) {
  if (n == 0) return true;
  if (!holds(first)) return false;
  for (Eigen::Index q = 0; q < n; ++q)
    if (q != first && !holds(q)) {
      first = q;
      return false;
    }
  return true;
}

/// Whether found(q) for some row q in [0, n), in the same order; the row found becomes `first`.
template <class Found>
bool some_row(Eigen::Index n, Eigen::Index& first, Found&& found) {
  if (n == 0) return false;
  if (found(first)) return true;
  for (Eigen::Index q = 0; q < n; ++q)
    if (q != first && found(q)) {
      first = q;
      return true;
    }
  return false;
}

}  // namespace switchyard::reach::detail
