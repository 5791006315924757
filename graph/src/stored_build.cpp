// build_graph through a result store (stored_build.hpp): the steps of a StoreSession with the
// missing tubes and pairs computed in this process. The names inside the stored texts are
// placeholders (store_names.hpp); the tests compare the JSON byte for byte with a build
// without the store, also for two modes of equal content (which share their rows: the pair
// (a, b) reads the row of (a, a)).

#include <switchyard/graph/stored_build.hpp>

#include <atomic>
#include <chrono>

#include <tbb/parallel_for.h>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/store_codec.hpp>

#ifndef SWITCHYARD_ANALYSIS_CODE
#error "SWITCHYARD_ANALYSIS_CODE (the fingerprint of the analysis sources) is set by graph/CMakeLists.txt"
#endif

namespace switchyard::graph {

std::string_view analysis_code_version() { return SWITCHYARD_ANALYSIS_CODE; }

std::string analyse_stored_pair(const PlaceholderModes& modes, std::size_t i, std::size_t j, const reach::ModeTube& tube,
                                const reach::PairOptions& options) {
  reach::PairOptions po = options;
  po.keep_table = false;  // each pair once: its table would only fill the tube's cache
  const reach::PairAnalysis pa = reach::analyse_pair(modes.sources[i], modes.targets[j], tube, po);
  return encode_pair_analysis(pa, [&](std::string_view s) { return store_text(s, i, j); });
}

StoredBuild build_graph_with_store(const ModeLibrary& library, const BuildOptions& options, ResultStore& store,
                                   const std::string& root_label) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = library.modes.size();
  const auto t0 = clock::now();
  StoreSession session(library, options, store);
  const PlaceholderModes& modes = session.modes();
  const std::vector<StoreSession::Row>& rows = session.rows();

  // --- the tubes of the modes with missing pairs: read, or computed and written ------------
  std::vector<reach::ModeTube> tubes(n);
  std::vector<char> computed(rows.size(), 0);
  tbb::parallel_for(std::size_t{0}, rows.size(), [&](std::size_t r) {
    const std::size_t i = rows[r].from;
    const std::string bytes = session.take_stored_tube(r);
    if (bytes.empty()) {
      tubes[i] = reach::mode_tube(modes.sources[i], options.tube);
      computed[r] = 1;
    } else {
      tubes[i] = decode_mode_tube(bytes, modes.sources[i].name);
    }
  });
  std::vector<char> has_tube(n, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    has_tube[rows[r].from] = 1;
    if (computed[r]) session.put_tube(rows[r].from, encode_mode_tube(tubes[rows[r].from]));
  }
  // Assumption 1 of every mode (graph/assumption1.hpp): on its tube when it was needed above,
  // else on a fresh one (not stored: a proof costs about one tube).
  std::vector<reach::InvarianceResult> assumption1(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (session.representative(i) == i) assumption1[i] = mode_assumption1(library.modes[i], options.tube, has_tube[i] ? &tubes[i] : nullptr);
  });
  const auto t1 = clock::now();

  // --- the missing pairs, written as they complete ---------------------------------------
  std::vector<std::pair<std::size_t, std::size_t>> missing;
  std::vector<std::atomic<std::size_t>> remaining(n);
  for (const StoreSession::Row& row : rows) {
    for (std::size_t j : row.targets) missing.emplace_back(row.from, j);
    remaining[row.from].store(row.targets.size());
  }
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, missing.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t q = r.begin(); q != r.end(); ++q) {
      const auto [i, j] = missing[q];
      session.put_pair(i, j, analyse_stored_pair(modes, i, j, tubes[i], options.pair));
      if (remaining[i].fetch_sub(1) == 1) tubes[i] = reach::ModeTube{};
    }
    const std::size_t now = done.fetch_add(r.size()) + r.size();
    if (options.progress) options.progress(now, missing.size());
  });
  std::vector<reach::ModeTube>().swap(tubes);
  const auto t2 = clock::now();

  StoredBuild out = session.finish(root_label, std::move(assumption1));
  out.built.timings.tubes = std::chrono::duration<double>(t1 - t0).count();
  out.built.timings.pairs += std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace switchyard::graph
