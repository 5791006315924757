#include <switchyard/graph/build.hpp>

#include <switchyard/graph/assumption1.hpp>

#include <atomic>
#include <chrono>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace switchyard::graph {

BuildOptions BuildOptions::from(const AnalysisSettings& settings) {
  BuildOptions o;
  o.tube = settings.tube;
  o.pair.horizon = settings.pair_horizon;
  o.pair.largest_product_when_not_product = settings.product_cover;
  o.graph.product_cover = settings.product_cover;
  return o;
}

BuiltGraph build_graph(const ModeLibrary& library, const BuildOptions& options) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = library.modes.size();
  BuiltGraph out;

  auto t0 = clock::now();
  std::vector<reach::ModeTube> tubes(n);
  const auto check_cancel = [&] {
    if (reach::cancel_requested(options.cancel)) throw reach::Cancelled("build_graph: cancelled");
  };
  std::vector<reach::InvarianceResult> assumption1(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (reach::cancel_requested(options.cancel)) return;
    tubes[i] = reach::mode_tube(library.modes[i], options.tube);
    assumption1[i] = mode_assumption1(library.modes[i], options.tube, &tubes[i]);
  });
  check_cancel();
  auto t1 = clock::now();

  out.pairs.resize(n * n);
  reach::PairOptions pair_options = options.pair;
  pair_options.keep_table = false;  // each pair once: do not keep N² tables in memory
  std::atomic<std::size_t> done{0};
  // A tube (with the samples and rows its pairs cached in it) is dropped as soon as the last
  // pair from its mode is done: the pairs of a mode run close together, so only a few tubes
  // hold their caches at any time, instead of all N until the end.
  std::vector<std::atomic<std::size_t>> left(n);
  for (auto& c : left) c.store(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n * n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      if (reach::cancel_requested(options.cancel)) return;
      const std::size_t i = k / n, j = k % n;
      out.pairs[k] = reach::analyse_pair(library.modes[i], library.modes[j], tubes[i], pair_options);
      if (left[i].fetch_sub(1) == 1) tubes[i] = reach::ModeTube{};
    }
    const std::size_t now = done.fetch_add(r.size()) + r.size();
    if (options.progress) options.progress(now, n * n);
  });
  check_cancel();
  auto t2 = clock::now();

  restrict_to_assumption1(out.pairs, assumption1, library.mode_names());
  out.graph = options.keep_pairs ? consistent_graph(library.mode_names(), out.pairs, options.graph)
                                 : consistent_graph(library.mode_names(), std::move(out.pairs), options.graph);
  out.graph.assumption1 = std::move(assumption1);
  auto t3 = clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  out.timings = {secs(t0, t1), secs(t1, t2), secs(t2, t3)};
  return out;
}

}  // namespace switchyard::graph
