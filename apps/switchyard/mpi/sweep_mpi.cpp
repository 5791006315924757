// switchyard sweep over MPI (sweep_mpi.hpp).

#include "sweep_mpi.hpp"

#include <algorithm>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace switchyard::cli {

namespace {

// Chunks of about 1/16 of a rank's share: small enough to balance points that cost from
// microseconds to milliseconds, large enough that a message carries thousands of points on a
// large grid.
std::size_t chunk_size(std::size_t count, int ranks) { return std::max<std::size_t>(1, count / (16 * static_cast<std::size_t>(ranks))); }

// Chunk k's points: per point its verdict byte and its two entry bounds.
std::string compute_chunk(std::size_t k, std::size_t count, std::size_t chunk, const SweepPointFn& point) {
  const std::size_t begin = k * chunk, end = std::min(count, begin + chunk);
  if (begin >= end) throw std::runtime_error("mpi: a sweep chunk past the grid");
  std::vector<reach::ConsistencyResult> results(end - begin);
  tbb::parallel_for(begin, end, [&](std::size_t c) { results[c - begin] = point(c); });
  std::string out;
  for (const reach::ConsistencyResult& r : results) {
    out += static_cast<char>(r.verdict);
    append_f64(out, r.entry_lower);
    append_f64(out, r.entry_upper);
  }
  return out;
}

}  // namespace

std::vector<reach::ConsistencyResult> sweep_points_mpi_root(const MpiSession& mpi, std::size_t count, const SweepPointFn& point,
                                                            const std::function<void(std::size_t, std::size_t)>& progress,
                                                            WorkQueueStats& stats) {
  const std::size_t chunk = chunk_size(count, mpi.size()), chunks = (count + chunk - 1) / chunk;
  std::vector<reach::ConsistencyResult> results(count);
  std::size_t done = 0;
  run_work_queue(
      mpi, chunks, [](std::size_t) { return std::string(); },
      [&](std::size_t k, std::string_view) { return compute_chunk(k, count, chunk, point); },
      [&](std::size_t k, std::string_view msg, int) {
        const std::size_t begin = k * chunk, end = std::min(count, begin + chunk);
        std::size_t at = 0;
        for (std::size_t c = begin; c < end; ++c) {
          if (at >= msg.size()) throw std::runtime_error("mpi: a truncated sweep result");
          const auto v = static_cast<unsigned char>(msg[at++]);
          if (v > static_cast<unsigned char>(reach::Consistency::Unknown)) throw std::runtime_error("mpi: a sweep result with no such verdict");
          results[c].verdict = static_cast<reach::Consistency>(v);
          results[c].entry_lower = read_f64(msg, at);
          results[c].entry_upper = read_f64(msg, at);
        }
        if (at != msg.size()) throw std::runtime_error("mpi: bytes after a sweep result");
        done += end - begin;
        if (progress) progress(done, count);
      },
      stats);
  return results;
}

void serve_sweep_points_mpi(const MpiSession& mpi, std::size_t count, const SweepPointFn& point) {
  const std::size_t chunk = chunk_size(count, mpi.size());
  serve_work_queue(mpi, [&](std::size_t k, std::string_view) { return compute_chunk(k, count, chunk, point); });
}

}  // namespace switchyard::cli
