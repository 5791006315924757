// Searching the consistent control mode graph with Boost.Graph.

#include <switchyard/graph/plan.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/property_map.hpp>
#include <fmt/format.h>

namespace switchyard::graph {

namespace {
using Index = Eigen::Index;
using CsrGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                                    boost::no_property, std::uint32_t, std::uint64_t>;
using Vertex = boost::graph_traits<CsrGraph>::vertex_descriptor;
using Edge = boost::graph_traits<CsrGraph>::edge_descriptor;

struct Found {
  Vertex v;
};

template <class Goal>
struct BfsStop : boost::default_bfs_visitor {
  const Goal* goal;
  std::vector<Vertex>* pred;
  void tree_edge(Edge e, const CsrGraph& g) const { (*pred)[boost::target(e, g)] = boost::source(e, g); }
  void discover_vertex(Vertex v, const CsrGraph&) const {
    if ((*goal)(v)) throw Found{v};
  }
};

// A colour map that needs no O(V) reset per query: a vertex is white unless its stamp is the
// current query's epoch (Boost.Graph's ReadWritePropertyMap concept).
struct StampColorMap {
  using key_type = Vertex;
  using value_type = boost::default_color_type;
  using reference = value_type;
  using category = boost::read_write_property_map_tag;
  std::uint32_t* stamp;
  boost::default_color_type* color;
  std::uint32_t epoch;
};
inline boost::default_color_type get(const StampColorMap& m, Vertex v) {
  return m.stamp[v] == m.epoch ? m.color[v] : boost::white_color;
}
inline void put(const StampColorMap& m, Vertex v, boost::default_color_type c) {
  m.stamp[v] = m.epoch;
  m.color[v] = c;
}

template <class Goal>
struct DijkstraStop : boost::default_dijkstra_visitor {
  const Goal* goal;
  void examine_vertex(Vertex v, const CsrGraph&) const {
    if ((*goal)(v)) throw Found{v};
  }
};

}  // namespace

bool box_contains(const Box& box, const Eigen::VectorXd& x) {
  if (x.size() != box.dim()) return false;
  const bool strict = box.boundary() == Boundary::Open;
  for (Index i = 0; i < x.size(); ++i) {
    const double lo = box.lower()(i), hi = box.upper()(i), v = x(i);
    if (strict ? !(lo < v && v < hi) : !(lo <= v && v <= hi)) return false;
  }
  return true;
}

std::string format_vector(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Index i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", v(i));
  return s + "]";
}

std::string format_box(const Box& b) {
  const bool o = b.boundary() == Boundary::Open;
  std::string s;
  for (Index i = 0; i < b.dim(); ++i) {
    s += fmt::format("{}{}{}, {}{}", i ? " x " : "", o ? "(" : "[", b.lower()(i), b.upper()(i), o ? ")" : "]");
  }
  return s;
}

Eigen::VectorXd choose_reference(const Box& box, const std::optional<Eigen::VectorXd>& preferred) {
  Eigen::VectorXd r(box.dim());
  const bool o = box.boundary() == Boundary::Open;
  for (Index i = 0; i < box.dim(); ++i) {
    const double lo = box.lower()(i), hi = box.upper()(i);
    if (std::isfinite(lo) && std::isfinite(hi)) {
      r(i) = lo + (hi - lo) / 2.0;
      continue;
    }
    double p = preferred && preferred->size() == box.dim() && std::isfinite((*preferred)(i)) ? (*preferred)(i) : 0.0;
    if (p < lo || (o && p == lo)) p = o ? lo + 1.0 : lo;
    if (p > hi || (o && p == hi)) p = o ? hi - 1.0 : hi;
    r(i) = p;
  }
  return r;
}

struct Planner::Impl {
  const ConsistentGraph* g = nullptr;
  std::vector<Box> refs;
  CsrGraph csr;
  std::vector<double> weight;  // by edge index
  // Scratch of the switch-count search, reused across queries (one query at a time).
  std::mutex scratch_mutex;
  std::vector<std::uint32_t> stamp;
  std::vector<boost::default_color_type> color;
  std::vector<Vertex> pred;
  std::uint32_t epoch = 0;
};

Planner::Planner(const ConsistentGraph& graph, std::vector<Box> mode_references) : impl_(std::make_unique<Impl>()) {
  if (mode_references.size() != graph.modes.size()) {
    throw std::invalid_argument(fmt::format("Planner: {} reference boxes for {} modes", mode_references.size(), graph.modes.size()));
  }
  impl_->g = &graph;
  impl_->refs = std::move(mode_references);
  const std::size_t T = graph.transitions.size();
  if (T >= (std::size_t{1} << 31)) throw std::invalid_argument("Planner: too many transitions for 32-bit submode ids");
  std::vector<std::pair<Vertex, Vertex>> edges;
  edges.reserve(T + graph.link_count());
  impl_->weight.reserve(T + graph.link_count());
  for (std::size_t t = 0; t < T; ++t) {
    edges.emplace_back(static_cast<Vertex>(2 * t), static_cast<Vertex>(2 * t + 1));  // exit(t) -> entry(t): the switch
    impl_->weight.push_back(graph.transitions[t].entry_upper);
    for (std::uint64_t k = graph.link_offsets[t]; k < graph.link_offsets[t + 1]; ++k) {  // entry(t) -> exit(b)
      edges.emplace_back(static_cast<Vertex>(2 * t + 1), static_cast<Vertex>(2 * std::size_t{graph.link_targets[k]}));
      impl_->weight.push_back(0.0);
    }
  }
  // Sources are sorted, so edge indices follow the order above (and `weight`).
  impl_->csr = CsrGraph(boost::edges_are_sorted, edges.begin(), edges.end(), static_cast<Vertex>(2 * T));
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;
const ConsistentGraph& Planner::graph() const { return *impl_->g; }

PlanResult Planner::plan(const PlanRequest& req) const {
  const ConsistentGraph& g = *impl_->g;
  const std::size_t n = g.modes.size();
  if (req.from >= n || req.to >= n) throw std::invalid_argument("plan: mode index out of range");
  const Box& RS = impl_->refs[req.from];
  const Box& RF = impl_->refs[req.to];
  auto check_dim = [](const std::optional<Eigen::VectorXd>& r, const Box& R, const std::string& what, const std::string& mode) {
    if (!r) return;
    if (r->size() != R.dim()) {
      throw std::invalid_argument(fmt::format("{} has {} components; mode {} has {} reference components", what, r->size(), mode, R.dim()));
    }
    if (!r->allFinite()) throw std::invalid_argument(fmt::format("{} must be finite, found {}", what, format_vector(*r)));
  };
  check_dim(req.from_ref, RS, "--from-ref", g.modes[req.from]);
  check_dim(req.to_ref, RF, "--to-ref", g.modes[req.to]);

  PlanResult res;
  if (req.from_ref && !box_contains(RS, *req.from_ref)) {
    res.status = PlanStatus::BadReference;
    res.message = fmt::format("the start reference {} is outside R_{} = {}", format_vector(*req.from_ref), g.modes[req.from], format_box(RS));
    return res;
  }
  if (req.to_ref && !box_contains(RF, *req.to_ref)) {
    res.status = PlanStatus::BadReference;
    res.message = fmt::format("the target reference {} is outside R_{} = {}", format_vector(*req.to_ref), g.modes[req.to], format_box(RF));
    return res;
  }
  // Assumption 1 (graph/assumption1.hpp): a plan neither starts, passes through nor ends at a
  // reference for which the mode is not proven to keep its trajectories in X_i. The
  // transitions are restricted already; the user's references and the ends are checked here.
  if (!g.assumption1.empty()) {
    for (const auto& [mode, ref, what] : {std::tuple{req.from, &req.from_ref, "start"}, std::tuple{req.to, &req.to_ref, "target"}}) {
      const reach::InvarianceResult& a1 = g.assumption1.at(mode);
      if (!a1.references) {
        res.status = PlanStatus::NoPath;
        res.message = fmt::format("Assumption 1 is not proven for mode {} for any reference, so no plan may {} in it ({})", g.modes[mode],
                                  std::string_view(what) == "start" ? "start" : "end", a1.reason);
        return res;
      }
      if (*ref && !box_contains(*a1.references, **ref)) {
        res.status = PlanStatus::BadReference;
        res.message = fmt::format("the {} reference {} is outside {}, where Assumption 1 is proven for mode {} ({}: {})", what,
                                  format_vector(**ref), format_box(*a1.references), g.modes[mode], reach::to_string(a1.verdict), a1.reason);
        return res;
      }
    }
  }
  // Zero switches: already in the target mode.
  if (req.from == req.to && (!req.from_ref || !req.to_ref || *req.from_ref == *req.to_ref)) {
    Plan p;
    const Box& allowed = g.assumption1.empty() ? RS : *g.assumption1[req.from].references;
    const Eigen::VectorXd r = req.from_ref ? *req.from_ref : req.to_ref ? *req.to_ref : choose_reference(allowed);
    p.steps.push_back({req.from, r, allowed});
    res.status = PlanStatus::Found;
    res.plan = std::move(p);
    return res;
  }

  // Search: sources are exit submodes of q_S that accept r_S, goals entry submodes of q_F that accept r_F.
  auto search = [&](bool use_from_ref, bool use_to_ref, std::vector<boost::default_color_type>* colors_out)
      -> std::optional<std::vector<Vertex>> {
    std::vector<Vertex> sources;
    for (std::uint32_t k = g.out_offsets[req.from]; k < g.out_offsets[req.from + 1]; ++k) {
      const std::uint32_t t = g.out_transitions[k];
      if (use_from_ref && req.from_ref && !box_contains(g.transitions[t].from_refs, *req.from_ref)) continue;
      sources.push_back(static_cast<Vertex>(2 * std::size_t{t}));
    }
    auto goal = [&](Vertex v) {
      if (v % 2 == 0) return false;
      const Transition& t = g.transitions[v / 2];
      return t.to == req.to && (!use_to_ref || !req.to_ref || box_contains(t.to_refs, *req.to_ref));
    };
    const std::size_t V = boost::num_vertices(impl_->csr);
    std::optional<Vertex> hit;
    // Fewest switches, the common query: BFS on reused scratch, O(visited) per query.
    if (req.cost == Cost::Switches && colors_out == nullptr) {
      Impl& im = *impl_;
      std::lock_guard<std::mutex> lock(im.scratch_mutex);
      if (im.stamp.size() != V) {
        im.stamp.assign(V, 0);
        im.color.assign(V, boost::white_color);
        im.pred.assign(V, 0);
        im.epoch = 0;
      }
      if (++im.epoch == 0) {  // wrapped: reset once every 2^32 queries
        std::fill(im.stamp.begin(), im.stamp.end(), 0);
        im.epoch = 1;
      }
      for (Vertex v : sources) im.pred[v] = v;
      StampColorMap cmap{im.stamp.data(), im.color.data(), im.epoch};
      boost::queue<Vertex> q;
      BfsStop<decltype(goal)> vis;
      vis.goal = &goal;
      vis.pred = &im.pred;
      try {
        boost::breadth_first_visit(impl_->csr, sources.begin(), sources.end(), q, vis, cmap);
      } catch (const Found& f) {
        hit = f.v;
      }
      if (!hit) return std::nullopt;
      std::vector<Vertex> path{*hit};
      while (im.pred[path.back()] != path.back()) path.push_back(im.pred[path.back()]);
      std::reverse(path.begin(), path.end());
      return path;
    }
    std::vector<Vertex> pred(V);
    for (std::size_t v = 0; v < V; ++v) pred[v] = static_cast<Vertex>(v);
    try {
      if (req.cost == Cost::Switches || colors_out != nullptr) {
        std::vector<boost::default_color_type> color(V, boost::white_color);
        auto cmap = boost::make_iterator_property_map(color.begin(), boost::get(boost::vertex_index, impl_->csr));
        boost::queue<Vertex> q;
        BfsStop<decltype(goal)> vis;
        vis.goal = &goal;
        vis.pred = &pred;
        try {
          boost::breadth_first_visit(impl_->csr, sources.begin(), sources.end(), q, vis, cmap);
        } catch (...) {
          if (colors_out != nullptr) *colors_out = color;
          throw;
        }
        if (colors_out != nullptr) *colors_out = color;
      } else {
        std::vector<double> dist(V, std::numeric_limits<double>::infinity());
        for (Vertex s : sources) dist[s] = 0.0;
        auto index = boost::get(boost::vertex_index, impl_->csr);
        auto wmap = boost::make_iterator_property_map(impl_->weight.begin(), boost::get(boost::edge_index, impl_->csr));
        DijkstraStop<decltype(goal)> vis;
        vis.goal = &goal;
        boost::dijkstra_shortest_paths_no_init(
            impl_->csr, sources.begin(), sources.end(), boost::make_iterator_property_map(pred.begin(), index),
            boost::make_iterator_property_map(dist.begin(), index), wmap, index, std::less<double>(),
            boost::closed_plus<double>(), 0.0, vis);
      }
    } catch (const Found& f) {
      hit = f.v;
    }
    if (!hit) return std::nullopt;
    std::vector<Vertex> path{*hit};
    while (pred[path.back()] != path.back()) path.push_back(pred[path.back()]);
    std::reverse(path.begin(), path.end());
    return path;
  };

  std::vector<boost::default_color_type> colors;
  std::optional<std::vector<Vertex>> path = search(true, true, nullptr);
  if (!path) {
    // Does a plan exist for other references?
    if ((req.from_ref || req.to_ref) && (path = search(false, false, nullptr))) {
      const Transition& first = g.transitions[path->front() / 2];
      const Transition& last = g.transitions[path->back() / 2];
      res.status = PlanStatus::BadReference;
      res.message = fmt::format(
          "no plan from {} to {} for the given reference(s); plans exist, for instance {} -> ... -> {} with r_{} in {} and "
          "r_{} in {}",
          g.modes[req.from], g.modes[req.to], g.modes[first.from], g.modes[last.to], g.modes[req.from],
          format_box(first.from_refs), g.modes[req.to], format_box(last.to_refs));
      if (req.from_ref && !box_contains(first.from_refs, *req.from_ref)) {
        res.message += fmt::format("; the start reference {} is not in {}", format_vector(*req.from_ref), format_box(first.from_refs));
      }
      if (req.to_ref && !box_contains(last.to_refs, *req.to_ref)) {
        res.message += fmt::format("; the target reference {} is not in {}", format_vector(*req.to_ref), format_box(last.to_refs));
      }
      return res;
    }
    // No plan at all: explain what blocks it, from what is reachable.
    (void)search(false, false, &colors);
    std::vector<bool> reached_mode(n, false);
    reached_mode[req.from] = true;
    std::vector<bool> entry_reached(g.transitions.size(), false);
    for (std::size_t t = 0; t < g.transitions.size(); ++t) {
      if (colors[2 * t + 1] != boost::white_color) {
        entry_reached[t] = true;
        reached_mode[g.transitions[t].to] = true;
      }
    }
    std::string reach_list;
    std::size_t reached_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!reached_mode[i]) continue;
      ++reached_count;
      if (reached_count <= 12) reach_list += (reach_list.empty() ? "" : ", ") + g.modes[i];
    }
    if (reached_count > 12) reach_list += fmt::format(", ... ({} modes)", reached_count);
    res.status = PlanStatus::NoPath;
    res.message = fmt::format("no plan from {} to {}: the modes reachable from {} are {{{}}}, and none of them can switch into {}",
                              g.modes[req.from], g.modes[req.to], g.modes[req.from], reach_list, g.modes[req.to]);
    for (std::size_t i = 0; i < n; ++i) {
      if (!reached_mode[i]) continue;
      const auto mi = static_cast<std::uint32_t>(i);
      if (const Rejection* r = g.rejection(mi, req.to)) {
        res.blocking.push_back({mi, req.to, r->reason});
        continue;
      }
      // (i, F) is a transition but its exit submode is not reachable: the links into it are missing.
      const Transition* tf = g.transition(mi, req.to);
      if (tf == nullptr || mi == req.from) continue;  // (S, F) would have been a source
      std::string why;
      {
        why = fmt::format("no submode link into {}^{}-{}: ", g.modes[i], g.modes[i], g.modes[req.to]);
        std::size_t shown = 0;
        for (std::uint32_t k = g.in_offsets[i]; k < g.in_offsets[i + 1]; ++k) {
          const Transition& a = g.transitions[g.in_transitions[k]];
          if (!entry_reached[g.in_transitions[k]]) continue;
          if (shown++ < 3) {
            why += fmt::format("{}R_{}^{}-{} = {} and R_{}^{}-{} = {} do not intersect", shown > 1 ? "; " : "", g.modes[i],
                               g.modes[a.from], g.modes[i], format_box(a.to_refs), g.modes[i], g.modes[i], g.modes[req.to],
                               format_box(tf->from_refs));
          }
        }
        if (shown > 3) why += fmt::format("; and {} more entries", shown - 3);
      }
      res.blocking.push_back({mi, req.to, why});
    }
    return res;
  }

  // --- the plan: submodes, references, switching conditions -----------------------------------
  Plan p;
  std::vector<std::uint32_t> ts;
  for (Vertex v : *path) {
    p.submodes.push_back(v);
    if (v % 2 == 0) ts.push_back(static_cast<std::uint32_t>(v / 2));
  }
  {
    const Transition& t0 = g.transitions[ts.front()];
    Eigen::VectorXd r = req.from_ref ? *req.from_ref : choose_reference(t0.from_refs);
    p.steps.push_back({req.from, r, t0.from_refs});
  }
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const Transition& t = g.transitions[ts[k]];
    if (k + 1 < ts.size()) {
      const Transition& next = g.transitions[ts[k + 1]];
      Box allowed = intersection(t.to_refs, next.from_refs);
      const std::optional<Eigen::VectorXd> pref = t.to == req.from ? req.from_ref : std::nullopt;
      p.steps.push_back({t.to, choose_reference(allowed, pref), allowed});
    } else {
      Eigen::VectorXd r = req.to_ref ? *req.to_ref : choose_reference(t.to_refs, t.to == req.from ? req.from_ref : std::nullopt);
      p.steps.push_back({t.to, r, t.to_refs});
    }
  }
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const Transition& t = g.transitions[ts[k]];
    PlanSwitch s{t.from, t.to, ts[k], t.entry_lower, t.entry_upper,
                 fmt::format("x in S_{}({}): switch at the first such time in mode {} (reached between {} s and {} s)",
                             g.modes[t.to], format_vector(p.steps[k + 1].reference), g.modes[t.from], t.entry_lower, t.entry_upper)};
    p.time_bound += t.entry_upper;
    p.switches.push_back(std::move(s));
  }
  res.status = PlanStatus::Found;
  res.plan = std::move(p);
  return res;
}

}  // namespace switchyard::graph
