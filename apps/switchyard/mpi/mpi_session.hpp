#pragma once
// MPI for one command (docs/graph.md, "Graph construction over MPI"): built only when CMake
// finds MPI (SWITCHYARD_HAVE_MPI), active only when the process was started by mpirun.

#include <functional>
#include <string>

namespace switchyard::cli {

/// Initialised when the process was started by mpirun or mpiexec (Open MPI's or PMI's
/// environment with more than one rank), finalised by the destructor. Only the main thread
/// calls MPI (MPI_THREAD_FUNNELED).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// The threads of one rank: the node's cores shared by the ranks on it.
  int threads_per_rank() const;
  /// Prints `message` (rank r: ...) and ends every rank of the job with `code` (MPI_Abort).
  [[noreturn]] void abort(int code, const std::string& message) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

/// Runs this rank's part of a command under mpirun with its share of the node's threads. Any
/// failure ends the whole job (MPI_Abort), so that no rank waits forever and rank 0 commits no
/// output: an ExitWith with its code and message, another exception with kInternal.
int run_rank(const MpiSession& mpi, const std::function<int()>& part);

}  // namespace switchyard::cli
