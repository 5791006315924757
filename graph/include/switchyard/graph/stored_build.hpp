#pragma once
// build_graph through a result store: computes only the tubes and pairs the store lacks and
// gives the same BuiltGraph, bit for bit, as build_graph without it (docs/graph.md,
// "The incremental store").

#include <cstddef>
#include <string>
#include <string_view>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/store_names.hpp>
#include <switchyard/graph/store_session.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>

namespace switchyard::graph {

/// A fingerprint of the analysis code this program was built from (the sources of sets and
/// reach, the compiler and the build type): part of the settings key.
std::string_view analysis_code_version();

/// The pair (i, j) analysed on the placeholder-named modes and encoded as the store keeps it
/// (store_text). `tube` is mode_tube(modes.sources[i], ...) or its decoded stored form. The one
/// analysis of a stored build, in one process or on an MPI rank.
std::string analyse_stored_pair(const PlaceholderModes& modes, std::size_t i, std::size_t j, const reach::ModeTube& tube,
                                const reach::PairOptions& options);

/// The build of `library` with `store`: the modes are looked up by content (their names and
/// their order do not matter), the missing tubes and pairs are computed (in parallel) and
/// written in transactions as they complete, and `root_label` (the library's path) is
/// recorded as a root for gc. Pairs are analysed with placeholder names, which their texts
/// keep in the store and which the library's names replace on the way out. Throws StoreError
/// when the store is unusable.
StoredBuild build_graph_with_store(const ModeLibrary& library, const BuildOptions& options, ResultStore& store,
                                   const std::string& root_label);

}  // namespace switchyard::graph
