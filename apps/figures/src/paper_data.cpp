#include <switchyard/figures/paper_data.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/helicopter/controller.hpp>
#include <switchyard/helicopter/parameters.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::figures {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The block of `set` that holds state coordinate c, and c's position inside it.
struct BlockRef {
  const ProductSet::Entry* entry = nullptr;
  Eigen::Index local = -1;
};

BlockRef find_block(const ProductSet& set, Eigen::Index c) {
  for (const ProductSet::Entry& e : set.blocks()) {
    for (std::size_t k = 0; k < e.coords.size(); ++k) {
      if (e.coords[k] == c) return {&e, static_cast<Eigen::Index>(k)};
    }
  }
  return {};
}

// The 1-D projection [lo, hi] of a block on its local coordinate (outer for H-polytopes: the
// block's bounds are used only when they are a box).
std::array<double, 2> block_range(const ProductSet::Block& b, Eigen::Index local) {
  return std::visit(
      [local](const auto& s) -> std::array<double, 2> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return {s.lower()(local), s.upper()(local)};
        } else if constexpr (std::is_same_v<T, Ball>) {
          return {s.center()(local) - s.radius(), s.center()(local) + s.radius()};
        } else if constexpr (std::is_same_v<T, Zonotope>) {
          return coordinate_range(s, local);
        } else {
          return {-kInf, kInf};  // an H-polytope: not needed by the figures, drawn as free
        }
      },
      b);
}

Boundary block_boundary(const ProductSet::Block& b) {
  return std::visit(
      [](const auto& s) -> Boundary {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box> || std::is_same_v<T, Ball>) {
          return s.boundary();
        } else {
          return Boundary::Closed;
        }
      },
      b);
}

helicopter::HelicopterMode mode_without_remainder(helicopter::ModeKind kind, const reach::TubeOptions& tube) {
  helicopter::HelicopterMode hm;
  hm.kind = kind;
  hm.controller = helicopter::make_controller(kind);
  hm.mode = helicopter::paper_mode_without_remainder(kind, hm.controller);
  hm.tube = reach::mode_tube(hm.mode, tube);
  hm.report = "no remainder bound (figures' fast mode)";
  return hm;
}

}  // namespace

DataOptions DataOptions::fast() {
  DataOptions o;
  o.with_remainder = false;
  o.tube.horizon = 30.0;
  o.tube.step = 0.1;
  o.with_graph = false;
  o.fan_runs = 2;
  o.final_dwell = 5.0;
  return o;
}

Projected project_product(const ProductSet& set, std::array<Eigen::Index, 2> coords) {
  for (Eigen::Index c : coords) {
    if (c < 0 || c >= set.dim())
      throw std::invalid_argument(fmt::format("project_product: coordinate {} outside [0, {})", c, set.dim()));
  }
  const BlockRef a = find_block(set, coords[0]);
  const BlockRef b = find_block(set, coords[1]);
  if (a.entry != nullptr && a.entry == b.entry) {
    const std::vector<Eigen::Index> local{a.local, b.local};
    return std::visit(
        [&local](const auto& s) -> Projected {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, HPolytope>) {
            throw std::invalid_argument("project_product: H-polytope blocks are not projected");
          } else {
            return project(s, local);
          }
        },
        a.entry->set);
  }
  Eigen::Vector2d lo(-kInf, -kInf);
  Eigen::Vector2d hi(kInf, kInf);
  bool open = false;
  const BlockRef refs[2] = {a, b};
  for (int i = 0; i < 2; ++i) {
    if (refs[i].entry == nullptr) continue;
    const auto r = block_range(refs[i].entry->set, refs[i].local);
    lo(i) = r[0];
    hi(i) = r[1];
    open = open || block_boundary(refs[i].entry->set) == Boundary::Open;
  }
  return Box(lo, hi, open ? Boundary::Open : Boundary::Closed);
}

ProductSet initial_set(const reach::SetpointMode& mode, const Eigen::VectorXd& r) {
  const Eigen::VectorXd shift = mode.initial_shift * r;
  ProductSet out(mode.state_dim());
  for (const ProductSet::Entry& e : mode.initial_base.blocks()) {
    Eigen::VectorXd t(static_cast<Eigen::Index>(e.coords.size()));
    for (std::size_t k = 0; k < e.coords.size(); ++k) t(static_cast<Eigen::Index>(k)) = shift(e.coords[k]);
    ProductSet::Block moved = std::visit(
        [&t](const auto& s) -> ProductSet::Block { return translate(s, t); }, e.set);
    out.add(e.coords, std::move(moved));
  }
  return out;
}

std::optional<Eigen::Index> tracked_position(const reach::SetpointMode& mode, Eigen::Index state) {
  for (std::size_t k = 0; k < mode.tracked.size(); ++k) {
    if (mode.tracked[k] == state) return static_cast<Eigen::Index>(k);
  }
  return std::nullopt;
}

std::array<double, 2> coordinate_range(const Zonotope& z, Eigen::Index coord) {
  if (coord < 0 || coord >= z.dim()) throw std::invalid_argument("coordinate_range: coordinate outside the zonotope");
  const double c = z.center()(coord);
  const double w = z.generators().row(coord).cwiseAbs().sum();
  return {c - w, c + w};
}

std::optional<std::size_t> first_sample_inside(const reach::SetpointMode& from, const reach::ModeTube& tube,
                                               const Eigen::VectorXd& r_from, const reach::SetpointMode& to,
                                               const Eigen::VectorXd& r_to) {
  const ProductSet target = initial_set(to, r_to);
  ProductSet local(static_cast<Eigen::Index>(from.tracked.size()));
  for (const ProductSet::Entry& e : target.blocks()) {
    std::vector<Eigen::Index> coords;
    for (Eigen::Index c : e.coords) {
      const auto p = tracked_position(from, c);
      if (!p) return std::nullopt;  // S_to bounds a coordinate the mode leaves free
      coords.push_back(*p);
    }
    local.add(coords, e.set);
  }
  for (std::size_t k = 0; k < tube.size(); ++k) {
    if (contains(local, reach::state_set_at(tube, k, r_from)).holds()) return k;
  }
  return std::nullopt;
}

std::size_t sample_at(const reach::ModeTube& tube, double t) {
  if (tube.times.empty()) throw std::invalid_argument("sample_at: empty tube");
  const auto it = std::lower_bound(tube.times.begin(), tube.times.end(), t);
  if (it == tube.times.end()) return tube.times.size() - 1;
  const std::size_t k = static_cast<std::size_t>(it - tube.times.begin());
  if (k > 0 && (t - tube.times[k - 1]) < (tube.times[k] - t)) return k - 1;
  return k;
}

std::string mode_markup(std::size_t index) { return fmt::format("q_{}", index + 1); }

render::GraphSpec graph_spec(const graph::ConsistentGraph& g) {
  render::GraphSpec spec;
  spec.left_to_right = true;
  spec.font_size = 10.0;
  for (std::size_t i = 0; i < g.mode_count(); ++i)
    spec.clusters.push_back({fmt::format("mode{}", i + 1), fmt::format("{}: {}", mode_markup(i), g.modes[i])});
  auto node_id = [](std::size_t submode) { return fmt::format("s{}", submode); };
  for (std::size_t t = 0; t < g.transitions.size(); ++t) {
    const graph::Transition& tr = g.transitions[t];
    const std::string sup = fmt::format("{}{}", tr.from + 1, tr.to + 1);
    const std::string star = tr.origin == graph::Origin::ProductCover ? "*" : "";
    spec.nodes.push_back({node_id(2 * t), fmt::format("q_{}^{{{}{}}}", tr.from + 1, sup, star),
                          static_cast<int>(tr.from)});
    // A self-transition q_i -> q_i has two copies in q_i with the same superscript: the entry
    // copy gets a prime.
    const std::string prime = tr.from == tr.to ? "\u2032" : "";
    spec.nodes.push_back({node_id(2 * t + 1), fmt::format("q_{}^{{{}{}{}}}", tr.to + 1, sup, star, prime),
                          static_cast<int>(tr.to)});
    spec.edges.push_back({node_id(2 * t), node_id(2 * t + 1), render::EdgeKind::Primary, "", true});
  }
  for (std::size_t a = 0; a < g.transitions.size(); ++a) {
    for (std::uint64_t k = g.link_offsets[a]; k < g.link_offsets[a + 1]; ++k) {
      const std::uint32_t b = g.link_targets[static_cast<std::size_t>(k)];
      spec.edges.push_back({node_id(2 * a + 1), node_id(2 * static_cast<std::size_t>(b)), render::EdgeKind::Secondary,
                            "", true});
    }
  }
  return spec;
}

PaperData compute_paper_data(const DataOptions& options) {
  using helicopter::ModeKind;
  PaperData d;
  if (options.with_remainder) {
    d.modes = helicopter::build_modes();
  } else {
    for (ModeKind k : helicopter::kAllModes) d.modes.push_back(mode_without_remainder(k, options.tube));
  }
  if (d.modes.size() != 4) throw std::runtime_error("compute_paper_data: expected the four helicopter modes");
  for (auto& hm : d.modes) {
    if (!options.with_remainder || !hm.fixed_point) {
      d.linearised.push_back(hm.mode.name);
      if (options.with_remainder) {
        const std::string report = hm.report;
        hm = mode_without_remainder(hm.kind, reach::TubeOptions{});
        hm.report = report + " The figures draw the tube of the linearised closed loop instead.";
      }
    }
  }
  const auto& hover = d.modes[0];
  const auto& cruise = d.modes[1];
  const auto& ascend = d.modes[2];
  d.c12 = reach::consistent_switch(hover.mode, cruise.mode, d.r1, d.r2, hover.tube);
  d.c23 = reach::consistent_switch(cruise.mode, ascend.mode, d.r2, d.r3, cruise.tube);
  d.inside12 = first_sample_inside(hover.mode, hover.tube, d.r1, cruise.mode, d.r2);
  d.inside23 = first_sample_inside(cruise.mode, cruise.tube, d.r2, ascend.mode, d.r3);

  if (options.with_graph) {
    auto build = [](const std::vector<helicopter::HelicopterMode>& ms, std::vector<reach::PairAnalysis>& pairs) {
      const std::size_t n = ms.size();
      pairs.assign(n * n, reach::PairAnalysis{});
      tbb::parallel_for(std::size_t{0}, n * n, [&](std::size_t ij) {
        pairs[ij] = reach::analyse_pair(ms[ij / n].mode, ms[ij % n].mode, ms[ij / n].tube);
      });
      std::vector<std::string> names;
      for (const auto& m : ms) names.push_back(m.mode.name);
      return graph::consistent_graph(names, pairs);
    };
    d.graph = build(d.modes, d.pairs);
    d.sound_transitions = d.graph->transitions.size();
    if (d.graph->transitions.empty() && d.linearised.size() < d.modes.size()) {
      std::vector<helicopter::HelicopterMode> lin;
      for (const auto& m : d.modes) lin.push_back(mode_without_remainder(m.kind, reach::TubeOptions{}));
      std::vector<reach::PairAnalysis> lin_pairs;
      graph::ConsistentGraph g = build(lin, lin_pairs);
      if (!g.transitions.empty()) {  // only worth showing when it has transitions
        d.graph = std::move(g);
        d.pairs = std::move(lin_pairs);
        d.graph_linearised = true;
      }
    }
  }

  helicopter::NonlinearOptions sim;
  sim.final_dwell = options.final_dwell;
  sim.simulation.output_step = 0.02;
  const std::vector<helicopter::SequenceStep> plan{
      {ModeKind::Hover, d.r1}, {ModeKind::Cruise, d.r2}, {ModeKind::Ascend, d.r3}};
  d.run = helicopter::simulate_sequence(d.modes, plan, helicopter::paper_initial_state(), sim);

  // Fig. 3: initial states of S_1(r_1) x S_in with the velocity on a circle of radius 3.9
  // (positions at the setpoint, so |(p - r_1, v)| = |v| < 4) and the inner state on a sphere of
  // radius 0.15 of S_in (inner radius 0.2).
  for (int k = 0; k < options.fan_runs; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / options.fan_runs;
    Eigen::Vector4d dev(std::cos(a), std::sin(a), std::cos(2 * a), std::sin(2 * a));
    dev *= 0.15 / dev.norm();
    Eigen::VectorXd x0 = helicopter::paper_initial_state(dev);
    x0(helicopter::PX) = d.r1(0);
    x0(helicopter::PZ) = d.r1(1);
    x0(helicopter::VX) = 3.9 * std::cos(a);
    x0(helicopter::VZ) = 3.9 * std::sin(a);
    d.fan_initial.push_back(x0);
    d.fan.push_back(helicopter::simulate_sequence(d.modes, plan, x0, sim));
  }

  // Fig. 1: the hover flow from the boundary of S_1(r_1) in (p_x, v_x), until the latest entry
  // time t* into S_2(r_2) (or 15 s when the switch is not proven).
  helicopter::NonlinearOptions hov;
  hov.simulation.output_step = 0.02;
  hov.final_dwell = d.c12.verdict == reach::Consistency::Consistent
                        ? d.c12.entry_upper
                        : (d.inside12 ? hover.tube.times[*d.inside12] : 15.0);
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 12.0;
    Eigen::VectorXd x0 = helicopter::paper_initial_state();
    x0(helicopter::PX) = d.r1(0) + 3.95 * std::cos(a);
    x0(helicopter::VX) = 3.95 * std::sin(a);
    x0(helicopter::PZ) = d.r1(1);
    x0(helicopter::VZ) = 0.0;
    d.hover_flows.push_back(helicopter::simulate_sequence(d.modes, {{ModeKind::Hover, d.r1}}, x0, hov));
  }
  return d;
}

}  // namespace switchyard::figures
