// switchyard graph over MPI (graph_mpi.hpp).

#include "graph_mpi.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/store_codec.hpp>

namespace switchyard::cli {

namespace sg = switchyard::graph;

namespace {

constexpr int kTagWork = 1;    // rank 0 -> worker: one int64, a row, or -1: stop
constexpr int kTagResult = 2;  // worker -> rank 0: int64 row, f64 seconds, then per pair u64 size + bytes

const sg::TextMap kSameText = [](std::string_view s) { return std::string(s); };

int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}

// Row i: its tube and its N pairs, each encoded, as one message body after the row index.
std::string compute_row(const sg::ModeLibrary& lib, const sg::BuildOptions& options, std::int64_t row) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = lib.modes.size(), i = static_cast<std::size_t>(row);
  const reach::ModeTube tube = reach::mode_tube(lib.modes[i], options.tube);
  reach::PairOptions po = options.pair;
  po.keep_table = false;
  std::vector<std::string> enc(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
    enc[j] = sg::encode_pair_analysis(reach::analyse_pair(lib.modes[i], lib.modes[j], tube, po), kSameText);
  });
  std::string out(reinterpret_cast<const char*>(&row), sizeof row);  // NOLINT: little-endian, like the codec
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.append(reinterpret_cast<const char*>(&seconds), sizeof seconds);  // NOLINT
  for (const std::string& e : enc) {
    const std::uint64_t len = e.size();
    out.append(reinterpret_cast<const char*>(&len), sizeof len);  // NOLINT
    out += e;
  }
  return out;
}

// Decodes a row message into pairs[row * n ...]; returns the row and adds its time to `stats`.
std::int64_t take_row(const std::string& msg, std::size_t n, std::vector<reach::PairAnalysis>& pairs, MpiBuildStats& stats) {
  std::int64_t row = -1;
  double seconds = 0;
  if (msg.size() < sizeof row + sizeof seconds) throw std::runtime_error("mpi: a result message without its row");
  std::memcpy(&row, msg.data(), sizeof row);
  std::memcpy(&seconds, msg.data() + sizeof row, sizeof seconds);
  if (row < 0 || static_cast<std::size_t>(row) >= n) throw std::runtime_error("mpi: a result for no such row");
  stats.row_seconds[static_cast<std::size_t>(row)] = seconds;
  std::size_t at = sizeof row + sizeof seconds;
  for (std::size_t j = 0; j < n; ++j) {
    std::uint64_t len = 0;
    if (msg.size() - at < sizeof len) throw std::runtime_error("mpi: a truncated result message");
    std::memcpy(&len, msg.data() + at, sizeof len);
    at += sizeof len;
    if (msg.size() - at < len) throw std::runtime_error("mpi: a truncated result message");
    pairs[static_cast<std::size_t>(row) * n + j] = sg::decode_pair_analysis(std::string_view(msg).substr(at, len), kSameText);
    at += len;
  }
  if (at != msg.size()) throw std::runtime_error("mpi: bytes after a result message");
  return row;
}

void send_work(std::int64_t row, int to) { MPI_Send(&row, 1, MPI_INT64_T, to, kTagWork, MPI_COMM_WORLD); }

// Waits for a message with `tag` from `source` without spinning: Open MPI's blocking calls
// busy-wait, which on oversubscribed cores takes the time of the ranks that compute.
MPI_Status wait_for(int source, int tag) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

std::string receive_result(int* from) {
  const MPI_Status st = wait_for(MPI_ANY_SOURCE, kTagResult);
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  std::string msg(static_cast<std::size_t>(count), '\0');
  MPI_Recv(msg.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  *from = st.MPI_SOURCE;
  return msg;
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

void MpiSession::abort(int code, const std::string& message) const {
  std::fprintf(stderr, "switchyard (MPI rank %d of %d): %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

sg::BuiltGraph build_graph_mpi_root(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options,
                                    MpiBuildStats& stats) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = lib.modes.size();
  const int workers = mpi.size() - 1;
  sg::BuiltGraph out;
  out.pairs.resize(n * n);
  stats.rows_per_rank.assign(static_cast<std::size_t>(mpi.size()), 0);
  stats.row_seconds.assign(n, 0.0);
  const auto t0 = clock::now();
  std::int64_t next = 0;
  const auto rows = static_cast<std::int64_t>(n);
  std::vector<int> in_flight(static_cast<std::size_t>(mpi.size()), 0);
  // Two rows in flight per worker, then one more per result; rank 0 takes a row whenever no
  // result is waiting.
  for (int round = 0; round < 2; ++round)
    for (int w = 1; w <= workers && next < rows; ++w) {
      send_work(next++, w);
      ++in_flight[static_cast<std::size_t>(w)];
    }
  std::size_t done = 0;
  auto handle = [&](const std::string& msg, int from) {
    take_row(msg, n, out.pairs, stats);
    stats.bytes_received += msg.size();
    stats.pairs_received += n;
    ++stats.rows_per_rank[static_cast<std::size_t>(from)];
    --in_flight[static_cast<std::size_t>(from)];
    ++done;
    if (next < rows) {
      send_work(next++, from);
      ++in_flight[static_cast<std::size_t>(from)];
    }
    if (options.progress) options.progress(done * n, n * n);
  };
  while (done < n) {
    int waiting = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &waiting, &st);
    if (waiting) {
      int from = 0;
      const std::string msg = receive_result(&from);
      handle(msg, from);
    } else if (next < rows) {
      const std::string msg = compute_row(lib, options, next++);
      take_row(msg, n, out.pairs, stats);
      ++stats.rows_per_rank[0];
      ++done;
      if (options.progress) options.progress(done * n, n * n);
    } else {
      int from = 0;
      const std::string msg = receive_result(&from);
      handle(msg, from);
    }
  }
  for (int w = 1; w <= workers; ++w) send_work(-1, w);
  const auto t1 = clock::now();
  // Assumption 1 on rank 0 (one tube per mode; the rows' tubes stay on their ranks).
  std::vector<reach::InvarianceResult> assumption1(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { assumption1[i] = sg::mode_assumption1(lib.modes[i], options.tube, nullptr); });
  sg::restrict_to_assumption1(out.pairs, assumption1, lib.mode_names());
  out.graph = sg::consistent_graph(lib.mode_names(), out.pairs, options.graph);
  out.graph.assumption1 = std::move(assumption1);
  const auto t2 = clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  out.timings = {0.0, secs(t0, t1), secs(t1, t2)};  // tubes are computed inside the rows
  return out;
}

void serve_graph_mpi_rows(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options) {
  (void)mpi;
  for (;;) {
    std::int64_t row = 0;
    (void)wait_for(0, kTagWork);
    MPI_Recv(&row, 1, MPI_INT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (row < 0) return;
    const std::string msg = compute_row(lib, options, row);
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
  }
}

}  // namespace switchyard::cli
