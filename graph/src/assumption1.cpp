#include <switchyard/graph/assumption1.hpp>

#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph/consistent_graph.hpp>

namespace switchyard::graph {

reach::InvarianceResult mode_assumption1(const reach::SetpointMode& mode, const reach::TubeOptions& options,
                                         const reach::ModeTube* graph_tube) {
  const auto& pieces = mode.dynamics.disturbance;
  const double last_start = pieces.size() >= 2 ? pieces[pieces.size() - 2].until : 0.0;
  const bool reuse = graph_tube != nullptr && !graph_tube->times.empty() && graph_tube->times.back() >= last_start;
  const reach::TubeOptions longer = reach::invariance_tube_options(mode, options);
  try {
    if (reuse) return reach::prove_invariance(mode, *graph_tube);
    return reach::prove_invariance(mode, reach::mode_tube(mode, longer));
  } catch (const std::exception& e) {
    // The longer tube may break a limit that the graph's tube does not: the assumption is then
    // unknown, the library is still fine.
    reach::InvarianceResult r;
    r.reason = fmt::format("the tube up to {:.6g} s that the proof needs cannot be computed: {}", longer.horizon, e.what());
    return r;
  }
}

namespace {

// box ∩ proven, or the reason why nothing is left.
std::optional<Box> restricted(const Box& box, const reach::InvarianceResult& a1) {
  if (!a1.references || a1.references->dim() != box.dim() || !intersects(box, *a1.references)) return std::nullopt;
  return intersection(box, *a1.references);
}

std::string why_not(const std::string& mode, const reach::InvarianceResult& a1) {
  if (!a1.references) return fmt::format("Assumption 1 is not proven for mode {} for any reference ({})", mode, a1.reason);
  return fmt::format("Assumption 1 is proven for mode {} only for references outside this pair's box ({})", mode, a1.reason);
}

}  // namespace

void restrict_to_assumption1(std::vector<reach::PairAnalysis>& pairs, const std::vector<reach::InvarianceResult>& assumption1,
                             const std::vector<std::string>& mode_names) {
  const std::size_t n = mode_names.size();
  if (assumption1.size() != n || pairs.size() != n * n)
    throw std::invalid_argument(fmt::format("restrict_to_assumption1: {} results and {} pairs for {} modes", assumption1.size(),
                                            pairs.size(), n));
  tbb::parallel_for(std::size_t{0}, n * n, [&](std::size_t k) {
    const std::size_t i = k / n, j = k % n;
    reach::PairAnalysis& p = pairs[k];
    if (p.verdict != reach::Consistency::Consistent) return;
    const auto drop = [&](std::size_t mode) {
      p.verdict = reach::Consistency::Unknown;
      p.shape = reach::ProductShape::Unknown;
      p.from_refs.reset();
      p.to_refs.reset();
      p.largest_product.reset();
      p.reason = fmt::format("{}; the pair itself: {}", why_not(mode_names[mode], assumption1[mode]), p.reason);
    };
    if (p.shape == reach::ProductShape::Product && p.from_refs && p.to_refs) {
      auto f = restricted(*p.from_refs, assumption1[i]);
      if (!f) return drop(i);
      auto t = restricted(*p.to_refs, assumption1[j]);
      if (!t) return drop(j);
      p.from_refs = std::move(f);
      p.to_refs = std::move(t);
      return;
    }
    if (p.largest_product) {
      auto f = restricted(p.largest_product->first, assumption1[i]);
      auto t = restricted(p.largest_product->second, assumption1[j]);
      if (f && t) p.largest_product = std::pair{std::move(*f), std::move(*t)};
      else p.largest_product.reset();
    }
  });
}

}  // namespace switchyard::graph
