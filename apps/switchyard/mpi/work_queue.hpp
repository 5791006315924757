#pragma once
// Work items handed out over MPI ranks on demand (docs/graph.md, "Graph construction over
// MPI"): the dynamic load balancing of `switchyard graph` and `switchyard sweep` under mpirun.
//
// Rank 0 keeps two items in flight at every worker (one more for each result it gets back) and
// computes one item at a time itself on a second thread, while its main thread answers the
// workers (every 0.5 ms at the latest), so that a worker never waits for rank 0 to finish an
// item. Items go to whichever rank asks next: a rank is idle at most for the last item.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mpi_session.hpp"

namespace switchyard::cli {

struct WorkQueueStats {
  std::vector<std::size_t> items_per_rank;  ///< items computed by each rank
  std::uint64_t bytes_sent = 0;             ///< item messages rank 0 sent
  std::uint64_t bytes_received = 0;         ///< result messages rank 0 received
};

/// The bytes that describe item k (rank 0; called once per item, in order, on its main thread).
using WorkItemFn = std::function<std::string(std::size_t k)>;
/// The result of item k from its description (any rank; may run threads of its own).
using WorkFn = std::function<std::string(std::size_t k, std::string_view item)>;
/// Rank 0 takes the result of item k computed by `rank` (on its main thread, one at a time).
using WorkTakeFn = std::function<void(std::size_t k, std::string_view result, int rank)>;

/// Rank 0: items 0 .. count - 1 over every rank; returns when each result was taken and the
/// workers were told to stop. An exception of `item`, `compute` or `take` propagates.
void run_work_queue(const MpiSession& mpi, std::size_t count, const WorkItemFn& item, const WorkFn& compute,
                    const WorkTakeFn& take, WorkQueueStats& stats);

/// Ranks > 0: computes the items rank 0 sends until it says stop.
void serve_work_queue(const MpiSession& mpi, const WorkFn& compute);

/// Little-endian framing of the messages (the codec's byte order).
void append_u64(std::string& out, std::uint64_t v);
void append_f64(std::string& out, double v);
void append_bytes(std::string& out, std::string_view bytes);  ///< u64 length, then the bytes
/// Reads from `in` at `at`, advancing it; throws std::runtime_error past the end.
std::uint64_t read_u64(std::string_view in, std::size_t& at);
double read_f64(std::string_view in, std::size_t& at);
std::string_view read_bytes(std::string_view in, std::size_t& at);

}  // namespace switchyard::cli
