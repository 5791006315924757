#include <switchyard/graph/guard_export.hpp>

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include <switchyard/graph/execute.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::graph {
namespace {

namespace sv = switchyard::supervisor;

double lo(const Interval& v) { return boost::numeric::lower(v); }
double hi(const Interval& v) { return boost::numeric::upper(v); }

/// One inequality α·y_K ≤ β (< β when strict) over a block's coordinates K of y = x − G r,
/// β already a lower bound of the exact right-hand side.
struct BlockRow {
  std::vector<double> alpha;  // |K| entries, exact
  double beta = 0;
  bool strict = false;
};

struct BlockRows {
  std::vector<BlockRow> rows;
  bool exact = true;
  bool available = true;
};

/// Rows α_k·y ≤ upper_k, −α_k·y ≤ −lower_k of a box (skipping infinite sides).
void box_rows(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, bool strict, BlockRows& out) {
  const auto d = static_cast<std::size_t>(lower.size());
  for (std::size_t k = 0; k < d; ++k) {
    const auto ki = static_cast<Eigen::Index>(k);
    if (std::isfinite(upper(ki))) {
      BlockRow r{std::vector<double>(d, 0.0), upper(ki), strict};
      r.alpha[k] = 1.0;
      out.rows.push_back(std::move(r));
    }
    if (std::isfinite(lower(ki))) {
      BlockRow r{std::vector<double>(d, 0.0), -lower(ki), strict};
      r.alpha[k] = -1.0;
      out.rows.push_back(std::move(r));
    }
  }
}

/// σ·(y − c) ≤ h for α = σ: β = lower bound of h + σ·c.
BlockRow shifted_row(std::vector<double> alpha, const Eigen::VectorXd& c, double h, bool strict) {
  Interval rhs(h);
  for (std::size_t k = 0; k < alpha.size(); ++k) rhs += Interval(alpha[k]) * Interval(c(static_cast<Eigen::Index>(k)));
  return BlockRow{std::move(alpha), lo(rhs), strict};
}

/// An inscribed polytope of the Euclidean ball: |y_k − c_k| ≤ h and, for 2 ≤ d ≤ 4, the 2^d
/// rows σ·(y − c) ≤ √2·h with h = ρ·cos(π/8) (the regular octagon in 2-D; its vertices
/// (h, (√2−1)h, 0, ...) have norm ρ). Above 4-D only the box, h = ρ/√d. h and √2·h are
/// rounded down.
void ball_rows(const Ball& b, BlockRows& out) {
  const auto d = static_cast<std::size_t>(b.center().size());
  const bool strict = b.boundary() == Boundary::Open;
  out.exact = false;  // an inscribed polytope is an inner approximation
  const Interval rho(b.radius());
  Interval h_iv;
  if (d == 1) {
    h_iv = rho;
  } else if (d <= 4) {
    h_iv = rho / sqrt(Interval(4.0) - Interval(2.0) * sqrt(Interval(2.0)));
  } else {
    h_iv = rho / sqrt(Interval(static_cast<double>(d)));
  }
  const double h = lo(h_iv);
  for (std::size_t k = 0; k < d; ++k) {
    std::vector<double> up(d, 0.0), dn(d, 0.0);
    up[k] = 1.0;
    dn[k] = -1.0;
    out.rows.push_back(shifted_row(up, b.center(), h, strict));
    out.rows.push_back(shifted_row(dn, b.center(), h, strict));
  }
  if (d >= 2 && d <= 4) {
    const double s = lo(Interval(h) * sqrt(Interval(2.0)));
    for (std::size_t mask = 0; mask < (std::size_t{1} << d); ++mask) {
      std::vector<double> sigma(d);
      for (std::size_t k = 0; k < d; ++k) sigma[k] = (mask >> k) & 1U ? -1.0 : 1.0;
      out.rows.push_back(shifted_row(sigma, b.center(), s, strict));
    }
  }
}

/// A zonotope that is a box (each generator has at most one non-zero entry), its exact facets
/// in 1-D and 2-D (normals ν = (−g_y, g_x), exact in double; support ν·c + Σ|ν·g| rounded
/// down), or unavailable.
void zonotope_rows(const Zonotope& z, BlockRows& out) {
  const Eigen::MatrixXd& G = z.generators();
  const Eigen::VectorXd& c = z.center();
  const Eigen::Index d = c.size(), m = G.cols();
  bool axis_aligned = true;
  for (Eigen::Index l = 0; l < m && axis_aligned; ++l) axis_aligned = (G.col(l).array() != 0.0).count() <= 1;
  if (axis_aligned) {
    // c ± Σ|g| per coordinate, both ends rounded inward.
    Eigen::VectorXd lower(d), upper(d);
    for (Eigen::Index k = 0; k < d; ++k) {
      Interval w(0.0);
      for (Eigen::Index l = 0; l < m; ++l) w += Interval(std::fabs(G(k, l)));
      lower(k) = hi(Interval(c(k)) - w);
      upper(k) = lo(Interval(c(k)) + w);
      if (lower(k) > upper(k)) {  // a flat coordinate: not representable as an inner box
        out.available = false;
        return;
      }
    }
    box_rows(lower, upper, false, out);
    out.exact = false;  // the inward rounding may cut a sliver
    return;
  }
  out.exact = false;
  if (d != 2) {
    out.available = false;
    return;
  }
  // Full-dimensional? Some pair of generators with a cross product proven non-zero.
  bool full = false;
  for (Eigen::Index a = 0; a < m && !full; ++a)
    for (Eigen::Index b = a + 1; b < m && !full; ++b) {
      const Interval cross = Interval(G(0, a)) * Interval(G(1, b)) - Interval(G(1, a)) * Interval(G(0, b));
      full = lo(cross) > 0 || hi(cross) < 0;
    }
  if (!full) {
    out.available = false;
    return;
  }
  for (Eigen::Index k = 0; k < m; ++k) {
    if (G(0, k) == 0.0 && G(1, k) == 0.0) continue;
    for (double sign : {1.0, -1.0}) {
      const std::vector<double> nu{-sign * G(1, k), sign * G(0, k)};
      Interval support = Interval(nu[0]) * Interval(c(0)) + Interval(nu[1]) * Interval(c(1));
      for (Eigen::Index l = 0; l < m; ++l) support += abs(Interval(nu[0]) * Interval(G(0, l)) + Interval(nu[1]) * Interval(G(1, l)));
      out.rows.push_back(BlockRow{nu, lo(support), false});
    }
  }
}

BlockRows block_rows(const ProductSet::Block& set) {
  BlockRows out;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          box_rows(s.lower(), s.upper(), s.boundary() == Boundary::Open, out);
        } else if constexpr (std::is_same_v<T, HPolytope>) {
          for (Eigen::Index k = 0; k < s.A().rows(); ++k) {
            std::vector<double> a(static_cast<std::size_t>(s.A().cols()));
            for (Eigen::Index i = 0; i < s.A().cols(); ++i) a[static_cast<std::size_t>(i)] = s.A()(k, i);
            out.rows.push_back(BlockRow{std::move(a), s.b()(k), s.boundary() == Boundary::Open});
          }
        } else if constexpr (std::is_same_v<T, Ball>) {
          ball_rows(s, out);
        } else {
          zonotope_rows(s, out);
        }
      },
      set);
  return out;
}

std::uint32_t add_box(sv::GuardTable& t, const Box& b) {
  sv::GuardBox g;
  g.begin = static_cast<std::uint32_t>(t.box_lower.size());
  g.dim = static_cast<std::uint32_t>(b.dim());
  g.open = b.boundary() == Boundary::Open ? 1 : 0;
  for (Eigen::Index k = 0; k < b.dim(); ++k) {
    t.box_lower.push_back(b.lower()(k));
    t.box_upper.push_back(b.upper()(k));
  }
  t.boxes.push_back(g);
  return static_cast<std::uint32_t>(t.boxes.size() - 1);
}

std::uint32_t add_values(sv::GuardTable& t, const Eigen::VectorXd& v) {
  const auto at = static_cast<std::uint32_t>(t.ref_values.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) t.ref_values.push_back(v(k));
  return at;
}

class TableBuilder {
 public:
  explicit TableBuilder(std::uint32_t n) { t_.state_dim = n; }

  /// The region {x : x − shift·r ∈ set} (shift empty: the set itself, no reference).
  std::uint32_t region(const ProductSet& set, const Eigen::MatrixXd* shift) {
    sv::GuardRegion g;
    g.row_begin = static_cast<std::uint32_t>(t_.rows.size());
    const std::uint32_t n = t_.state_dim;
    const bool moves = shift != nullptr && shift->cols() > 0 && (shift->array() != 0.0).any();
    const auto m = moves ? static_cast<std::uint32_t>(shift->cols()) : 0U;
    for (const auto& e : set.blocks()) {
      const BlockRows br = block_rows(e.set);
      g.exact = g.exact && br.exact;
      g.available = g.available && br.available;
      for (const BlockRow& br_row : br.rows) {
        sv::GuardRow row;
        row.coef = static_cast<std::uint32_t>(t_.coefficients.size());
        row.ref_count = m;
        row.bound = br_row.beta;
        row.strict = br_row.strict ? 1 : 0;
        std::vector<double> a(n + m, 0.0);
        for (std::size_t k = 0; k < e.coords.size(); ++k) a[static_cast<std::size_t>(e.coords[k])] = br_row.alpha[k];
        double err = 0.0;
        for (std::uint32_t j = 0; j < m; ++j) {
          // c_j = −Σ_k α_k G(K_k, j), outward: the midpoint, its error at most the width.
          Interval c(0.0);
          for (std::size_t k = 0; k < e.coords.size(); ++k)
            c -= Interval(br_row.alpha[k]) * Interval((*shift)(e.coords[k], static_cast<Eigen::Index>(j)));
          a[n + j] = mid(c);
          err = std::max(err, width(c));
        }
        row.ref_error = err;
        t_.coefficients.insert(t_.coefficients.end(), a.begin(), a.end());
        t_.rows.push_back(row);
      }
    }
    g.row_end = static_cast<std::uint32_t>(t_.rows.size());
    t_.regions.push_back(g);
    return static_cast<std::uint32_t>(t_.regions.size() - 1);
  }
  sv::GuardTable& table() { return t_; }

 private:
  sv::GuardTable t_;
};

sv::GuardTable modes_table(const std::vector<reach::SetpointMode>& modes) {
  if (modes.empty()) throw std::invalid_argument("guard_table: expected at least one mode");
  const auto n = static_cast<std::uint32_t>(modes.front().state_dim());
  TableBuilder b(n);
  for (const auto& m : modes) {
    if (m.state_dim() != static_cast<Eigen::Index>(n))
      throw std::invalid_argument(fmt::format("guard_table: mode '{}' has {} states, expected {}", m.name, m.state_dim(), n));
    sv::GuardMode gm;
    gm.name = m.name;
    gm.ref_dim = static_cast<std::uint32_t>(m.reference_dim());
    gm.references = add_box(b.table(), m.references);
    gm.initial = b.region(m.initial_base, &m.initial_shift);
    gm.constraints = b.region(m.constraints, nullptr);
    b.table().modes.push_back(std::move(gm));
  }
  return std::move(b.table());
}

}  // namespace

sv::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes) {
  sv::GuardTable t = modes_table(modes);
  sv::validate(t);
  return t;
}

sv::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes, const Plan& plan) {
  sv::GuardTable t = modes_table(modes);
  if (plan.steps.empty() || plan.switches.size() + 1 != plan.steps.size())
    throw std::invalid_argument("guard_table: a plan needs at least one step and one switch fewer than steps");
  for (const PlanStep& s : plan.steps) {
    if (s.mode >= modes.size()) throw std::invalid_argument("guard_table: the plan names a mode index out of range");
    sv::GuardPlanStep g;
    g.mode = s.mode;
    g.reference = add_values(t, s.reference);
    g.allowed = add_box(t, s.allowed);
    t.plan_steps.push_back(g);
  }
  for (const PlanSwitch& s : plan.switches) t.plan_switches.push_back({s.entry_lower, s.entry_upper});
  sv::validate(t);
  return t;
}

sv::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes, const ConsistentGraph& graph) {
  sv::GuardTable t = modes_table(modes);
  if (graph.modes.size() != modes.size()) throw std::invalid_argument("guard_table: the graph has a different number of modes");
  for (const Transition& tr : graph.transitions) {
    sv::GuardTransition g;
    g.from = tr.from;
    g.to = tr.to;
    g.from_refs = add_box(t, tr.from_refs);
    g.to_refs = add_box(t, tr.to_refs);
    g.entry_lower = tr.entry_lower;
    g.entry_upper = tr.entry_upper;
    const Eigen::VectorXd r = choose_reference(tr.to_refs);
    g.default_to_ref = add_values(t, r);
    t.transitions.push_back(g);
  }
  sv::validate(t);
  return t;
}

}  // namespace switchyard::graph
