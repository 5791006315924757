// Algorithm 1: mode interconnections from R^ij, then the N³ submode interconnections.

#include <switchyard/graph/consistent_graph.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace switchyard::graph {

namespace {

using Index = Eigen::Index;

bool open(const Box& b) { return b.boundary() == Boundary::Open; }

std::string box_text(const Box& b) {
  std::string s;
  for (Index i = 0; i < b.dim(); ++i) {
    s += fmt::format("{}{}{}, {}{}", i ? " x " : "", open(b) ? "(" : "[", b.lower()(i), b.upper()(i), open(b) ? ")" : "]");
  }
  return s;
}

}  // namespace

bool intersects(const Box& a, const Box& b) {
  if (a.dim() != b.dim()) throw std::invalid_argument(fmt::format("intersects: dimensions {} and {} differ", a.dim(), b.dim()));
  const bool strict = open(a) || open(b);
  for (Index i = 0; i < a.dim(); ++i) {
    const double lo = std::max(a.lower()(i), b.lower()(i));
    const double hi = std::min(a.upper()(i), b.upper()(i));
    if (strict ? !(lo < hi) : !(lo <= hi)) return false;
  }
  return true;
}

Box intersection(const Box& a, const Box& b) {
  if (!intersects(a, b)) throw std::invalid_argument(fmt::format("intersection: {} and {} do not intersect", box_text(a), box_text(b)));
  return Box(a.lower().cwiseMax(b.lower()), a.upper().cwiseMin(b.upper()),
             open(a) || open(b) ? Boundary::Open : Boundary::Closed);
}

const char* to_string(Origin o) { return o == Origin::Paper ? "paper" : "product-cover"; }

const char* to_string(RejectionKind k) {
  switch (k) {
    case RejectionKind::NotConsistent: return reach::to_string(reach::Consistency::NotConsistent);
    case RejectionKind::NotProduct: return reach::to_string(reach::ProductShape::NotProduct);
    case RejectionKind::Unknown: break;
  }
  return reach::to_string(reach::Consistency::Unknown);
}

double ConsistentGraph::edge_density() const {
  const double n = static_cast<double>(modes.size());
  return n == 0 ? 0.0 : static_cast<double>(transitions.size()) / (n * n);
}

std::string ConsistentGraph::submode_name(std::size_t submode) const {
  const Transition& t = transitions.at(submode / 2);
  const std::string& owner = modes[submode % 2 == 0 ? t.from : t.to];
  // A self-transition's two copies live in the same mode with the same superscript: the entry
  // copy is primed (as Fig. 6 primes it), so every submode has its own name.
  const bool primed = submode % 2 == 1 && t.from == t.to;
  return fmt::format("{}^{}-{}{}{}", owner, modes[t.from], modes[t.to], t.origin == Origin::ProductCover ? "*" : "",
                     primed ? "'" : "");
}

std::uint32_t ConsistentGraph::submode_mode(std::size_t submode) const {
  const Transition& t = transitions.at(submode / 2);
  return submode % 2 == 0 ? t.from : t.to;
}

const Transition* ConsistentGraph::transition(std::uint32_t from, std::uint32_t to) const {
  if (from >= modes.size()) return nullptr;
  for (std::uint32_t k = out_offsets[from]; k < out_offsets[from + 1]; ++k) {
    const Transition& t = transitions[out_transitions[k]];
    if (t.to == to) return &t;
  }
  return nullptr;
}

const Rejection* ConsistentGraph::rejection(std::uint32_t from, std::uint32_t to) const {
  auto it = std::lower_bound(rejected.begin(), rejected.end(), std::pair{from, to},
                             [](const Rejection& r, const std::pair<std::uint32_t, std::uint32_t>& k) {
                               return r.from < k.first || (r.from == k.first && r.to < k.second);
                             });
  return it != rejected.end() && it->from == from && it->to == to ? &*it : nullptr;
}

namespace {

// A field of a pair result for the graph: copied from a const pair, moved from one the caller
// gave up (consistent_graph's rvalue overload).
template <class T>
std::remove_const_t<T> take(T& field) {
  return std::move(field);
}

// The mode interconnections: a transition when R^ij = R_i^ij x R_j^ij is non-empty, else a
// rejection with its reason. Pairs is `const std::vector<PairAnalysis>` or the vector itself.
template <class Pairs>
void mode_interconnections(ConsistentGraph& g, const std::vector<std::string>& mode_names, Pairs& pairs,
                           const GraphOptions& options) {
  const std::size_t n = mode_names.size();
  if (pairs.size() != n * n) {
    throw std::invalid_argument(fmt::format("consistent_graph: expected {} x {} = {} pair results, found {}", n, n, n * n, pairs.size()));
  }
  if (n > std::numeric_limits<std::uint32_t>::max() / 2) throw std::invalid_argument("consistent_graph: too many modes");
  std::size_t products = 0;
  for (const reach::PairAnalysis& p : pairs)
    if (p.verdict == reach::Consistency::Consistent && p.shape == reach::ProductShape::Product) ++products;
  g.transitions.reserve(products);
  g.rejected.reserve(pairs.size() - products);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      auto& p = pairs[i * n + j];
      const auto fi = static_cast<std::uint32_t>(i);
      const auto tj = static_cast<std::uint32_t>(j);
      if (p.verdict == reach::Consistency::Consistent && p.shape == reach::ProductShape::Product) {
        if (!p.from_refs || !p.to_refs) {
          throw std::invalid_argument(fmt::format("consistent_graph: pair ({}, {}) is a Product without from_refs/to_refs",
                                                  mode_names[i], mode_names[j]));
        }
        g.transitions.push_back({fi, tj, take(*p.from_refs), take(*p.to_refs), p.entry_lower, p.entry_upper, Origin::Paper,
                                 take(p.reason), take(p.explanation)});
        continue;
      }
      if (options.product_cover && p.verdict == reach::Consistency::Consistent && p.largest_product &&
          p.shape != reach::ProductShape::Product) {
        g.transitions.push_back({fi, tj, take(p.largest_product->first), take(p.largest_product->second), p.entry_lower,
                                 p.entry_upper, Origin::ProductCover,
                                 fmt::format("beyond the paper: product box inside a non-product R^ij ({})", p.reason),
                                 take(p.explanation)});
        continue;
      }
      Rejection r{fi, tj, RejectionKind::Unknown, take(p.reason), take(p.witness), take(p.explanation)};
      if (p.verdict == reach::Consistency::NotConsistent) {
        r.kind = RejectionKind::NotConsistent;
      } else if (p.verdict == reach::Consistency::Consistent && p.shape == reach::ProductShape::NotProduct) {
        r.kind = RejectionKind::NotProduct;
      } else {
        r.kind = RejectionKind::Unknown;
      }
      if (r.reason.empty()) r.reason = "no reason given by the analysis";
      g.rejected.push_back(std::move(r));
    }
  }
}

// The submode interconnections (the N³ part) of a graph whose transitions are in place.
void submode_interconnections(ConsistentGraph& g) {
  const std::size_t n = g.modes.size();
  const auto& mode_names = g.modes;
  const std::size_t T = g.transitions.size();
  if (T > std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("consistent_graph: too many transitions");

  // --- transitions per mode, out (contiguous, since sorted by from) and in ----------------------
  g.out_offsets.assign(n + 1, 0);
  g.in_offsets.assign(n + 1, 0);
  for (const Transition& t : g.transitions) {
    ++g.out_offsets[t.from + 1];
    ++g.in_offsets[t.to + 1];
  }
  for (std::size_t i = 0; i < n; ++i) {
    g.out_offsets[i + 1] += g.out_offsets[i];
    g.in_offsets[i + 1] += g.in_offsets[i];
  }
  g.out_transitions.resize(T);
  g.in_transitions.resize(T);
  {
    std::vector<std::uint32_t> in_fill(g.in_offsets.begin(), g.in_offsets.end() - 1);
    for (std::size_t t = 0; t < T; ++t) {
      g.out_transitions[t] = static_cast<std::uint32_t>(t);
      g.in_transitions[in_fill[g.transitions[t].to]++] = static_cast<std::uint32_t>(t);
    }
  }

  // --- flat bounds: per mode, the entry boxes R_j^ij and the exit boxes R_j^jk ---------------
  // Layout per box: m lower bounds then m upper bounds; one byte per box for Open.
  std::vector<Index> ref_dim(n, -1);
  for (const Transition& t : g.transitions) {
    for (auto [mode, box] : {std::pair{t.from, &t.from_refs}, std::pair{t.to, &t.to_refs}}) {
      if (ref_dim[mode] < 0) ref_dim[mode] = box->dim();
      if (ref_dim[mode] != box->dim()) {
        throw std::invalid_argument(fmt::format("consistent_graph: reference boxes of mode {} have dimensions {} and {}",
                                                mode_names[mode], ref_dim[mode], box->dim()));
      }
    }
  }
  std::vector<std::size_t> in_base(n + 1, 0), out_base(n + 1, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const auto m2 = static_cast<std::size_t>(2 * std::max<Index>(ref_dim[j], 0));
    in_base[j + 1] = in_base[j] + m2 * (g.in_offsets[j + 1] - g.in_offsets[j]);
    out_base[j + 1] = out_base[j] + m2 * (g.out_offsets[j + 1] - g.out_offsets[j]);
  }
  std::vector<double> in_b(in_base[n]), out_b(out_base[n]);
  std::vector<unsigned char> in_open(T), out_open(T);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
    const auto m = static_cast<std::size_t>(std::max<Index>(ref_dim[j], 0));
    for (std::uint32_t k = g.in_offsets[j]; k < g.in_offsets[j + 1]; ++k) {
      const Box& b = g.transitions[g.in_transitions[k]].to_refs;
      double* dst = in_b.data() + in_base[j] + 2 * m * (k - g.in_offsets[j]);
      for (std::size_t d = 0; d < m; ++d) {
        dst[d] = b.lower()(static_cast<Index>(d));
        dst[m + d] = b.upper()(static_cast<Index>(d));
      }
      in_open[k] = open(b) ? 1 : 0;
    }
    for (std::uint32_t k = g.out_offsets[j]; k < g.out_offsets[j + 1]; ++k) {
      const Box& b = g.transitions[g.out_transitions[k]].from_refs;
      double* dst = out_b.data() + out_base[j] + 2 * m * (k - g.out_offsets[j]);
      for (std::size_t d = 0; d < m; ++d) {
        dst[d] = b.lower()(static_cast<Index>(d));
        dst[m + d] = b.upper()(static_cast<Index>(d));
      }
      out_open[k] = open(b) ? 1 : 0;
    }
  });

  // --- Determine submode interconnections: entry(a) -> exit(b) when R_j^ij ∩ R_j^jk ≠ ∅ --------
  // Two passes over the same intersections (count, then fill) so that nothing is allocated per
  // intersection and the result is one flat array.
  auto for_links = [&](std::size_t j, auto&& emit) {
    const auto m = static_cast<std::size_t>(std::max<Index>(ref_dim[j], 0));
    const std::uint32_t e0 = g.in_offsets[j], e1 = g.in_offsets[j + 1];
    const std::uint32_t x0 = g.out_offsets[j], x1 = g.out_offsets[j + 1];
    const double* eb = in_b.data() + in_base[j];
    const double* xb = out_b.data() + out_base[j];
    for (std::uint32_t e = e0; e < e1; ++e) {
      const double* el = eb + 2 * m * (e - e0);
      const double* eh = el + m;
      for (std::uint32_t x = x0; x < x1; ++x) {
        const double* xl = xb + 2 * m * (x - x0);
        const double* xh = xl + m;
        const bool strict = (in_open[e] | out_open[x]) != 0;
        bool ok = true;
        for (std::size_t d = 0; d < m; ++d) {
          const double lo = el[d] > xl[d] ? el[d] : xl[d];
          const double hi = eh[d] < xh[d] ? eh[d] : xh[d];
          ok &= strict ? (lo < hi) : (lo <= hi);
        }
        if (ok) emit(g.in_transitions[e], g.out_transitions[x]);
      }
    }
  };
  std::vector<std::uint64_t> count(T + 1, 0);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
    for_links(j, [&](std::uint32_t a, std::uint32_t) { ++count[a + 1]; });
  });
  for (std::size_t t = 0; t < T; ++t) count[t + 1] += count[t];
  g.link_offsets = count;
  g.link_targets.resize(g.link_offsets[T]);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
    for_links(j, [&](std::uint32_t a, std::uint32_t b) { g.link_targets[count[a]++] = b; });
  });
}

}  // namespace

ConsistentGraph consistent_graph(const std::vector<std::string>& mode_names, const std::vector<reach::PairAnalysis>& pairs,
                                 const GraphOptions& options) {
  ConsistentGraph g;
  g.modes = mode_names;
  mode_interconnections(g, mode_names, pairs, options);
  submode_interconnections(g);
  return g;
}

ConsistentGraph consistent_graph(const std::vector<std::string>& mode_names, std::vector<reach::PairAnalysis>&& pairs,
                                 const GraphOptions& options) {
  ConsistentGraph g;
  g.modes = mode_names;
  mode_interconnections(g, mode_names, pairs, options);
  std::vector<reach::PairAnalysis>().swap(pairs);  // freed before the N³ part's arrays are made
  submode_interconnections(g);
  return g;
}

}  // namespace switchyard::graph
