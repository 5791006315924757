// MPI for one command (mpi_session.hpp).

#include "mpi_session.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "../cli.hpp"

namespace switchyard::cli {

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}

}  // namespace

MpiSession::MpiSession() {
  const int launched = std::max(env_int("OMPI_COMM_WORLD_SIZE"), env_int("PMI_SIZE"));
  if (launched <= 1) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

int MpiSession::threads_per_rank() const {
  const int per_node = std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE"));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / per_node);
}

void MpiSession::abort(int code, const std::string& message) const {
  std::fprintf(stderr, "switchyard (MPI rank %d of %d): %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

int run_rank(const MpiSession& mpi, const std::function<int()>& part) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(mpi.threads_per_rank()));
  try {
    return part();
  } catch (const ExitWith& e) {
    mpi.abort(e.code, e.message);
  } catch (const std::exception& e) {
    mpi.abort(kInternal, fmt::format("internal error: {}", e.what()));
  }
}

}  // namespace switchyard::cli
