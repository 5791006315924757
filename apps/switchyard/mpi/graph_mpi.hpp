#pragma once
// switchyard graph over MPI (docs/graph.md, "Graph construction over MPI"): built only when
// CMake finds MPI (SWITCHYARD_HAVE_MPI), used only when the process was started by mpirun.
//
// The unit of work is a row: the tube of source mode i and its N pairs (i, j) (the pairs of a
// row share the tube). Rank 0 hands rows out on request, two in flight per worker so a worker
// never waits for the next one, and computes rows itself between messages; every rank analyses
// a row with its threads (oneTBB). Results travel as encode_pair_analysis bytes, which decode
// to the same values bit for bit, so rank 0's graph and JSON are the one-process ones.

#include <cstdint>
#include <string>
#include <vector>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>

namespace switchyard::cli {

/// MPI for one command: initialised when the process was started by mpirun or mpiexec (Open
/// MPI's or PMI's environment with more than one rank), finalised by the destructor.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Prints `message` (rank r: ...) and ends every rank of the job with `code` (MPI_Abort).
  [[noreturn]] void abort(int code, const std::string& message) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

struct MpiBuildStats {
  std::vector<std::size_t> rows_per_rank;  ///< rows computed by each rank
  std::uint64_t bytes_received = 0;        ///< result bytes rank 0 received
  std::uint64_t pairs_received = 0;
  std::vector<double> row_seconds;  ///< wall seconds of each row (its tube and N pairs) where computed
};

/// Rank 0: hands out the rows, computes rows itself, gathers, builds the graph.
graph::BuiltGraph build_graph_mpi_root(const MpiSession& mpi, const graph::ModeLibrary& library, const graph::BuildOptions& options,
                                       MpiBuildStats& stats);
/// Ranks > 0: compute the rows rank 0 sends until it says stop.
void serve_graph_mpi_rows(const MpiSession& mpi, const graph::ModeLibrary& library, const graph::BuildOptions& options);

}  // namespace switchyard::cli
