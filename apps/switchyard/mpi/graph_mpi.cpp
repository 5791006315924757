// switchyard graph over MPI (graph_mpi.hpp).

#include "graph_mpi.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <tbb/parallel_for.h>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/store_codec.hpp>
#include <switchyard/graph/stored_build.hpp>

#include "work_queue.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;

namespace {

using clock = std::chrono::steady_clock;

const sg::TextMap kSameText = [](std::string_view s) { return std::string(s); };

double seconds_since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }

// Row i: its wall seconds, then its N pairs, each encoded.
std::string compute_row(const sg::ModeLibrary& lib, const sg::BuildOptions& options, std::size_t i) {
  const auto t0 = clock::now();
  const std::size_t n = lib.modes.size();
  const reach::ModeTube tube = reach::mode_tube(lib.modes[i], options.tube);
  reach::PairOptions po = options.pair;
  po.keep_table = false;
  std::vector<std::string> enc(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
    enc[j] = sg::encode_pair_analysis(reach::analyse_pair(lib.modes[i], lib.modes[j], tube, po), kSameText);
  });
  std::string out;
  append_f64(out, seconds_since(t0));
  for (const std::string& e : enc) append_bytes(out, e);
  return out;
}

// Decodes row i's result, computed by `rank`, into pairs[i * n ...].
void take_row(std::string_view msg, std::size_t i, int rank, std::size_t n, std::vector<reach::PairAnalysis>& pairs,
              MpiBuildStats& stats) {
  std::size_t at = 0;
  stats.row_seconds[i] = read_f64(msg, at);
  for (std::size_t j = 0; j < n; ++j) pairs[i * n + j] = sg::decode_pair_analysis(read_bytes(msg, at), kSameText);
  if (at != msg.size()) throw std::runtime_error("mpi: bytes after a result message");
  if (rank != 0) stats.pairs_received += n;
}

// A row of a store build: its source, its missing targets, and its stored tube (or none).
std::string store_row_item(const sg::StoreSession::Row& row, std::string tube) {
  std::string out;
  append_u64(out, row.from);
  append_u64(out, row.targets.size());
  for (std::size_t j : row.targets) append_u64(out, j);
  append_bytes(out, tube);
  return out;
}

// A store row's result: its wall seconds, the tube when this rank computed it (else empty),
// then the row's pairs as the store keeps them (analyse_stored_pair).
std::string compute_store_row(const sg::PlaceholderModes& modes, const sg::BuildOptions& options, std::string_view item) {
  const auto t0 = clock::now();
  std::size_t at = 0;
  const std::size_t i = read_u64(item, at), count = read_u64(item, at);
  if (i >= modes.sources.size() || count > modes.sources.size()) throw std::runtime_error("mpi: a row for no such mode");
  std::vector<std::size_t> targets(count);
  for (std::size_t& j : targets) {
    j = read_u64(item, at);
    if (j >= modes.targets.size()) throw std::runtime_error("mpi: a row with no such target");
  }
  const std::string_view stored = read_bytes(item, at);
  const reach::ModeTube tube = stored.empty() ? reach::mode_tube(modes.sources[i], options.tube)
                                              : sg::decode_mode_tube(stored, modes.sources[i].name);
  std::vector<std::string> enc(count);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t q) { enc[q] = sg::analyse_stored_pair(modes, i, targets[q], tube, options.pair); });
  std::string out;
  append_f64(out, seconds_since(t0));
  append_bytes(out, stored.empty() ? sg::encode_mode_tube(tube) : std::string());
  for (const std::string& e : enc) append_bytes(out, e);
  return out;
}

// Puts a store row's result, computed by `rank` (which was sent `tube_sent` bytes of stored tube).
void take_store_row(std::string_view msg, const sg::StoreSession::Row& row, int rank, std::size_t tube_sent, sg::StoreSession& session,
                    MpiBuildStats& stats) {
  std::size_t at = 0;
  stats.row_seconds[row.from] = read_f64(msg, at);
  const std::string_view tube = read_bytes(msg, at);
  if (!tube.empty()) session.put_tube(row.from, std::string(tube));
  if (rank != 0) stats.tube_bytes_received += tube.size();
  for (std::size_t j : row.targets) session.put_pair(row.from, j, std::string(read_bytes(msg, at)));
  if (at != msg.size()) throw std::runtime_error("mpi: bytes after a result message");
  if (rank != 0) {
    stats.pairs_received += row.targets.size();
    stats.tube_bytes_sent += tube_sent;
  }
}

void copy_queue_stats(const WorkQueueStats& q, MpiBuildStats& stats) {
  stats.rows_per_rank = q.items_per_rank;
  stats.bytes_sent = q.bytes_sent;
  stats.bytes_received = q.bytes_received;
}

// Assumption 1 on rank 0 for the modes in `which` (one tube per mode; the rows' tubes stay on
// their ranks).
std::vector<reach::InvarianceResult> assumption1_of(const sg::ModeLibrary& lib, const sg::BuildOptions& options,
                                                    const std::vector<char>& which) {
  std::vector<reach::InvarianceResult> out(lib.modes.size());
  tbb::parallel_for(std::size_t{0}, lib.modes.size(), [&](std::size_t i) {
    if (which[i]) out[i] = sg::mode_assumption1(lib.modes[i], options.tube, nullptr);
  });
  return out;
}

}  // namespace

sg::BuiltGraph build_graph_mpi_root(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options,
                                    MpiBuildStats& stats) {
  const std::size_t n = lib.modes.size();
  sg::BuiltGraph out;
  out.pairs.resize(n * n);
  stats.row_seconds.assign(n, 0.0);
  const auto t0 = clock::now();
  std::size_t done = 0;
  WorkQueueStats queue;
  run_work_queue(
      mpi, n, [](std::size_t) { return std::string(); },
      [&](std::size_t i, std::string_view) { return compute_row(lib, options, i); },
      [&](std::size_t i, std::string_view msg, int rank) {
        take_row(msg, i, rank, n, out.pairs, stats);
        if (options.progress) options.progress(++done * n, n * n);
      },
      queue);
  copy_queue_stats(queue, stats);
  const double pairs_seconds = seconds_since(t0);
  const auto t1 = clock::now();
  std::vector<reach::InvarianceResult> assumption1 = assumption1_of(lib, options, std::vector<char>(n, 1));
  sg::restrict_to_assumption1(out.pairs, assumption1, lib.mode_names());
  out.graph = options.keep_pairs ? sg::consistent_graph(lib.mode_names(), out.pairs, options.graph)
                                 : sg::consistent_graph(lib.mode_names(), std::move(out.pairs), options.graph);
  out.graph.assumption1 = std::move(assumption1);
  out.timings = {0.0, pairs_seconds, seconds_since(t1)};  // tubes are computed inside the rows
  return out;
}

void serve_graph_mpi_rows(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options) {
  serve_work_queue(mpi, [&](std::size_t i, std::string_view) {
    if (i >= lib.modes.size()) throw std::runtime_error("mpi: a row for no such mode");
    return compute_row(lib, options, i);
  });
}

sg::StoredBuild build_graph_mpi_store_root(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options,
                                           sg::ResultStore& store, const std::string& root_label, MpiBuildStats& stats) {
  const std::size_t n = lib.modes.size();
  const auto t0 = clock::now();
  sg::StoreSession session(lib, options, store);
  const std::vector<sg::StoreSession::Row>& rows = session.rows();
  const double lookup_seconds = seconds_since(t0);
  const auto t1 = clock::now();
  stats.row_seconds.assign(n, 0.0);
  std::size_t total = 0, done = 0;
  for (const auto& row : rows) total += row.targets.size();
  std::vector<std::size_t> tube_sent(rows.size(), 0);
  WorkQueueStats queue;
  run_work_queue(
      mpi, rows.size(),
      [&](std::size_t r) {
        std::string tube = session.take_stored_tube(r);
        tube_sent[r] = tube.size();
        return store_row_item(rows[r], std::move(tube));
      },
      [&](std::size_t, std::string_view item) { return compute_store_row(session.modes(), options, item); },
      [&](std::size_t r, std::string_view msg, int rank) {
        take_store_row(msg, rows[r], rank, tube_sent[r], session, stats);
        done += rows[r].targets.size();
        if (options.progress) options.progress(done, total);
      },
      queue);
  copy_queue_stats(queue, stats);
  std::vector<char> representative(n, 0);
  for (std::size_t i = 0; i < n; ++i) representative[i] = session.representative(i) == i;
  std::vector<reach::InvarianceResult> assumption1 = assumption1_of(lib, options, representative);
  const double pairs_seconds = seconds_since(t1);
  sg::StoredBuild out = session.finish(root_label, std::move(assumption1));
  out.built.timings.tubes = lookup_seconds;  // the lookups; tubes are computed inside the rows
  out.built.timings.pairs += pairs_seconds;
  return out;
}

void serve_graph_mpi_store_rows(const MpiSession& mpi, const sg::ModeLibrary& lib, const sg::BuildOptions& options) {
  const sg::PlaceholderModes modes = sg::placeholder_modes(lib);
  serve_work_queue(mpi, [&](std::size_t, std::string_view item) { return compute_store_row(modes, options, item); });
}

}  // namespace switchyard::cli
