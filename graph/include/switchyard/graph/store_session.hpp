#pragma once
// A build through the result store in steps (docs/graph.md, "The incremental store"): look up
// what the store holds, compute the missing pairs (here, or on other processes: switchyard graph
// under MPI), then finish. build_graph_with_store (stored_build.hpp) is these steps with the
// missing pairs computed in this process.

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/store_names.hpp>
#include <switchyard/reach/invariance.hpp>

namespace switchyard::graph {

/// What a stored build read and what it computed.
struct StoreStats {
  std::size_t tubes_computed = 0, tubes_read = 0;
  std::size_t pairs_computed = 0, pairs_read = 0;
};

struct StoredBuild {
  BuiltGraph built;
  StoreStats stats;
};

/// One store build of one library. The store's connection belongs to the session (and its
/// writer thread) from construction to finish().
class StoreSession {
 public:
  /// A source mode with missing pairs: its library index and the targets it lacks (ascending).
  /// Only the first of equal modes appears, as a source and as a target (equal modes share
  /// their rows).
  struct Row {
    std::size_t from = 0;
    std::vector<std::size_t> targets;
  };

  /// Looks the modes and the settings up (inserting new ones), reads the stored pairs, and the
  /// stored tubes of the rows. Throws StoreError when the store is unusable,
  /// std::invalid_argument for names the placeholders cannot hold (store_names.hpp).
  StoreSession(const ModeLibrary& library, const BuildOptions& options, ResultStore& store);
  ~StoreSession();
  StoreSession(const StoreSession&) = delete;
  StoreSession& operator=(const StoreSession&) = delete;

  /// The copies of the modes a missing pair is analysed on (placeholder names), so that its
  /// texts are the store's.
  const PlaceholderModes& modes() const { return modes_; }
  /// The rows with missing pairs, by source index.
  const std::vector<Row>& rows() const { return rows_; }
  /// The first library index of a mode with the content of mode i.
  std::size_t representative(std::size_t i) const { return rep_[i]; }
  /// The stored tube (encode_mode_tube) of rows()[r], moved out; empty when it must be computed.
  std::string take_stored_tube(std::size_t r);

  /// A computed tube of mode i (encode_mode_tube), queued for writing.
  void put_tube(std::size_t i, std::string bytes);
  /// The result of the missing pair (i, j), encoded with store_text; queued for writing.
  /// Safe to call from several threads for distinct pairs.
  void put_pair(std::size_t i, std::size_t j, std::string bytes);

  /// Writes what is queued, records `root_label` as a root, decodes every pair with the
  /// library's names and runs Algorithm 1. `assumption1[i]` must be set for every
  /// representative mode i (mode_assumption1); the others get their representative's. Every
  /// missing pair must have been put. The timings are those of this step (pairs: decoding;
  /// graph: Algorithm 1); the caller adds its own. Throws StoreError (a failed write).
  StoredBuild finish(const std::string& root_label, std::vector<reach::InvarianceResult> assumption1);

 private:
  class Writer;
  const ModeLibrary& library_;
  const BuildOptions& options_;
  ResultStore& store_;
  PlaceholderModes modes_;
  std::vector<StoreId> ids_;
  StoreId settings_ = 0;
  std::vector<std::size_t> rep_;
  std::vector<std::string> enc_;  // N x N: the encoded result of each representative pair
  std::vector<Row> rows_;
  std::vector<std::string> stored_tubes_;  // per row
  StoreStats stats_;
  std::atomic<std::size_t> pairs_put_{0};
  std::unique_ptr<Writer> writer_;
};

}  // namespace switchyard::graph
