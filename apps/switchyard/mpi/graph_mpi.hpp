#pragma once
// switchyard graph over MPI (docs/graph.md, "Graph construction over MPI"), with or without
// the result store.
//
// The unit of work is a row: the tube of source mode i and its pairs (i, j) (the pairs of a
// row share the tube), handed out by the work queue (work_queue.hpp); every rank analyses a
// row with its threads (oneTBB). Results travel as encode_pair_analysis bytes, which decode to
// the same values bit for bit, so rank 0's graph and JSON are the one-process ones.
//
// With the store, rank 0 alone opens it: it looks up what the store holds (StoreSession) and
// hands out only the rows with missing pairs, each with its targets and its stored tube (or
// none: then the rank computes it and sends it back). Every rank analyses the placeholder-named
// copies of the modes, as build_graph_with_store does, so the bytes it sends are the store's;
// rank 0 writes them.

#include <cstdint>
#include <string>
#include <vector>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/store_session.hpp>

#include "mpi_session.hpp"

namespace switchyard::cli {

struct MpiBuildStats {
  std::vector<std::size_t> rows_per_rank;  ///< rows computed by each rank
  std::uint64_t bytes_sent = 0;            ///< row messages rank 0 sent (with the store: targets and tubes)
  std::uint64_t bytes_received = 0;        ///< result bytes rank 0 received
  std::uint64_t tube_bytes_sent = 0;       ///< of bytes_sent: stored tubes sent with their rows
  std::uint64_t tube_bytes_received = 0;   ///< of bytes_received: computed tubes sent back
  std::uint64_t pairs_received = 0;        ///< pairs in the result messages (rank 0's own rows not counted)
  std::vector<double> row_seconds;  ///< wall seconds of each row (its tube and pairs) where computed
};

/// Rank 0: hands out the rows, computes rows itself, gathers, builds the graph.
graph::BuiltGraph build_graph_mpi_root(const MpiSession& mpi, const graph::ModeLibrary& library, const graph::BuildOptions& options,
                                       MpiBuildStats& stats);
/// Ranks > 0: compute the rows rank 0 sends until it says stop.
void serve_graph_mpi_rows(const MpiSession& mpi, const graph::ModeLibrary& library, const graph::BuildOptions& options);

/// Rank 0 of a store build: the build of build_graph_with_store (same graph, same store
/// contents and counts), its missing rows computed over the ranks. Throws StoreError.
graph::StoredBuild build_graph_mpi_store_root(const MpiSession& mpi, const graph::ModeLibrary& library,
                                              const graph::BuildOptions& options, graph::ResultStore& store,
                                              const std::string& root_label, MpiBuildStats& stats);
/// Ranks > 0 of a store build: compute the rows rank 0 sends until it says stop.
void serve_graph_mpi_store_rows(const MpiSession& mpi, const graph::ModeLibrary& library, const graph::BuildOptions& options);

}  // namespace switchyard::cli
