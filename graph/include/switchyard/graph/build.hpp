#pragma once
// The whole of Algorithm 1 on a mode library: N tubes, N² pairwise analyses, then the graph.

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/reach/cancelled.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>

namespace switchyard::graph {

struct BuildOptions {
  reach::TubeOptions tube;
  reach::PairOptions pair;
  GraphOptions graph;
  /// Called from worker threads with (pairs done, pairs total) now and then; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  /// Checked between tubes and between pairs (may be null): once it is set, no new tube or
  /// pair starts and build_graph throws reach::Cancelled when the running ones have finished.
  /// The Python module sets it on Ctrl-C.
  const std::atomic<bool>* cancel = nullptr;
  /// Whether BuiltGraph::pairs still holds the N² results once the graph is built. false: they
  /// are moved into the graph's transitions and rejections (consistent_graph's rvalue
  /// overload) and `pairs` is empty, so that a large build holds each result once (the
  /// command line, which reads only the graph).
  bool keep_pairs = true;

  /// The settings a library file carries ([analysis]).
  static BuildOptions from(const AnalysisSettings& settings);
};

/// Wall-clock seconds of each stage.
struct BuildTimings {
  double tubes = 0;
  double pairs = 0;
  double graph = 0;
};

struct BuiltGraph {
  ConsistentGraph graph;
  std::vector<reach::PairAnalysis> pairs;  ///< N x N, row-major: pairs[i * N + j] is R^ij
  BuildTimings timings;
};

/// mode_tube for every mode (in parallel, oneTBB), analyse_pair for every ordered pair (in
/// parallel; pairs share the tube of their source mode), then consistent_graph. Throws
/// reach::Cancelled when options.cancel is set before the pairs are done.
BuiltGraph build_graph(const ModeLibrary& library, const BuildOptions& options);
inline BuiltGraph build_graph(const ModeLibrary& library) { return build_graph(library, BuildOptions::from(library.analysis)); }

}  // namespace switchyard::graph
