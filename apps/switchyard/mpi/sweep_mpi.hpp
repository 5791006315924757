#pragma once
// switchyard sweep over MPI (docs/graph.md, "Sweep over MPI"): the grid's points in chunks,
// handed out by the work queue (work_queue.hpp). Every rank evaluates the same point function
// (consistent_switch on its own copy of the tube); a point's result travels as its verdict and
// its two entry bounds (17 bytes, the doubles' bits), which is what the sweep writes.

#include <cstddef>
#include <functional>
#include <vector>

#include <switchyard/reach/pair_analysis.hpp>

#include "mpi_session.hpp"
#include "work_queue.hpp"

namespace switchyard::cli {

/// The result of grid point c (any rank; called from several threads at once).
using SweepPointFn = std::function<reach::ConsistencyResult(std::size_t c)>;

/// Rank 0: the `count` points over every rank; each result holds the verdict and the entry
/// bounds (not the reason, the witness or the explanation). `progress(done, count)` after each
/// chunk.
std::vector<reach::ConsistencyResult> sweep_points_mpi_root(const MpiSession& mpi, std::size_t count, const SweepPointFn& point,
                                                            const std::function<void(std::size_t, std::size_t)>& progress,
                                                            WorkQueueStats& stats);
/// Ranks > 0: evaluate the chunks rank 0 sends until it says stop (`count` as on rank 0).
void serve_sweep_points_mpi(const MpiSession& mpi, std::size_t count, const SweepPointFn& point);

}  // namespace switchyard::cli
