#pragma once
// Random libraries of first-order modes (tests/reach/first_order_oracle.hpp) and the
// measurement of analyse_pair against their closed-form truth: the true product pairs found,
// the true volume covered, and anything unsound. docs/reach.md, "Completeness on first-order
// families".

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <switchyard/reach.hpp>

#include "first_order_oracle.hpp"

namespace first_order {

using namespace switchyard;
using namespace switchyard::reach;

inline SetpointMode setpoint_mode(const Mode& m, const std::string& name) {
  const auto n = static_cast<Eigen::Index>(m.n());
  auto v = [](const std::vector<double>& x) { return Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())).eval(); };
  Eigen::VectorXd rate(n);
  for (Eigen::Index l = 0; l < n; ++l) rate(l) = -static_cast<double>(m.k[static_cast<std::size_t>(l)]);
  std::vector<std::string> names;
  std::vector<Eigen::Index> tracked;
  for (Eigen::Index l = 0; l < n; ++l) {
    names.push_back(fmt::format("x{}", l));
    tracked.push_back(l);
  }
  SetpointMode s{.name = name,
                 .state_names = names,
                 .references = Box(v(m.r_lo), v(m.r_hi), m.r_closed ? Boundary::Closed : Boundary::Open),
                 .equilibrium_offset = Eigen::VectorXd::Zero(n),
                 .equilibrium_map = Eigen::MatrixXd::Identity(n, n),
                 .tracked = tracked,
                 .dynamics = {rate.asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Zero(n, 1), {}},
                 .initial_base = ProductSet(n),
                 .initial_shift = m.moving ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n)) : Eigen::MatrixXd(Eigen::MatrixXd::Zero(n, n)),
                 .constraints = ProductSet(n)};
  std::vector<Eigen::Index> all(tracked.begin(), tracked.end());
  s.initial_base.add(all, Box(v(m.s_lo), v(m.s_hi), m.s_closed ? Boundary::Closed : Boundary::Open));
  s.constraints.add(all, Box(v(m.x_lo), v(m.x_hi), m.x_closed ? Boundary::Closed : Boundary::Open));
  return s;
}

/// A random library of `count` modes in dimension n. Numbers are multiples of 1/8 (exact).
/// X_i is the hull of S_i(R_i) and R_i widened per side by 0 (touching, one side in three) or
/// by 1/4 .. 2: Assumption 1 holds when X_i is closed; an open X_i touched by S_i fails it.
inline std::vector<Mode> random_library(std::mt19937_64& rng, std::size_t count, std::size_t n) {
  auto eighth = [&](double lo, double hi) {
    return std::round(std::uniform_real_distribution<double>(lo, hi)(rng) * 8.0) / 8.0;
  };
  auto coin = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  std::vector<Mode> lib;
  for (std::size_t q = 0; q < count; ++q) {
    Mode m;
    m.moving = coin(0.5);
    m.s_closed = coin(0.5);
    m.x_closed = coin(0.7);
    m.r_closed = coin(0.5);
    for (std::size_t l = 0; l < n; ++l) {
      m.k.push_back(static_cast<int>(std::uniform_int_distribution<int>(1, 3)(rng)));
      const double rlo = eighth(-1.5, 1);
      m.r_lo.push_back(rlo);
      m.r_hi.push_back(rlo + eighth(0.25, 2));
      double slo, shi, xl, xh;
      if (m.moving) {
        slo = -eighth(0.25, 1.5);
        shi = eighth(0.25, 1.5);
        xl = std::min(m.r_lo[l] + slo, m.r_lo[l]);
        xh = std::max(m.r_hi[l] + shi, m.r_hi[l]);
      } else {
        slo = eighth(-2.5, 1);
        shi = slo + eighth(0.5, 3);
        xl = std::min(slo, m.r_lo[l]);
        xh = std::max(shi, m.r_hi[l]);
      }
      m.s_lo.push_back(slo);
      m.s_hi.push_back(shi);
      m.x_lo.push_back(coin(1.0 / 3) ? xl : xl - eighth(0.25, 2));
      m.x_hi.push_back(coin(1.0 / 3) ? xh : xh + eighth(0.25, 2));
    }
    lib.push_back(m);
  }
  return lib;
}

/// The truth of one pair on a grid of cell centres (double arithmetic, per-axis tables):
/// the share of R_i × R_j in R^ij, and whether the grid's consistent set is a product.
struct GridTruth {
  double share = 0.0;
  bool product = false;
  bool empty = true;
  std::vector<double> some_ri, some_rj;  ///< a consistent grid pair, when not empty
};

inline GridTruth grid_truth(const Mode& i, const Mode& j, int g) {
  const std::size_t n = i.n();
  const int gj = j.moving ? g : 1;  // a fixed S_j does not depend on r_j
  auto centre = [](double lo, double hi, int c, int count) { return lo + (hi - lo) * (c + 0.5) / count; };
  // axes[l][a * gj + b]: axis l at r_il = centre a, r_jl = centre b.
  std::vector<std::vector<AxisTruth<double>>> axes(n);
  for (std::size_t l = 0; l < n; ++l)
    for (int a = 0; a < g; ++a)
      for (int b = 0; b < gj; ++b)
        axes[l].push_back(pair_axis<double>(i, j, l, centre(i.r_lo[l], i.r_hi[l], a, g), centre(j.r_lo[l], j.r_hi[l], b, gj)));
  std::size_t cells = 1;
  for (std::size_t l = 0; l < n; ++l) cells *= static_cast<std::size_t>(g * gj);
  std::map<std::vector<int>, char> pi, pj;
  std::size_t good = 0;
  std::vector<int> ia(n), ib(n);
  std::vector<AxisTruth<double>> sel(n);
  GridTruth gt;
  for (std::size_t c = 0; c < cells; ++c) {
    std::size_t rem = c;
    for (std::size_t l = 0; l < n; ++l) {
      const auto cell = rem % static_cast<std::size_t>(g * gj);
      rem /= static_cast<std::size_t>(g * gj);
      ia[l] = static_cast<int>(cell) / gj;
      ib[l] = static_cast<int>(cell) % gj;
      sel[l] = axes[l][cell];
    }
    if (!axes_consistent(sel)) continue;
    ++good;
    pi[ia] = 1;
    pj[ib] = 1;
    if (gt.empty) {
      for (std::size_t l = 0; l < n; ++l) {
        gt.some_ri.push_back(centre(i.r_lo[l], i.r_hi[l], ia[l], g));
        gt.some_rj.push_back(centre(j.r_lo[l], j.r_hi[l], ib[l], gj));
      }
    }
    gt.empty = false;
  }
  gt.share = static_cast<double>(good) / static_cast<double>(cells);
  gt.product = good > 0 && good == pi.size() * pj.size();
  return gt;
}

inline double volume(const Box& b) {
  double v = 1.0;
  for (Eigen::Index l = 0; l < b.dim(); ++l) v *= std::max(0.0, b.upper()(l) - b.lower()(l));
  return v;
}

/// Whether the box Bi × Bj lies in the true R^ij: exact tests at its corners, centre and
/// random points (the truth is monotone on pieces; the corners are where a box fails first).
inline bool box_inside_truth(const Mode& i, const Mode& j, const Box& bi, const Box& bj, std::mt19937_64& rng,
                             int random_points) {
  const std::size_t n = i.n();
  std::vector<double> lo, hi;
  for (std::size_t l = 0; l < n; ++l) {
    lo.push_back(bi.lower()(static_cast<Eigen::Index>(l)));
    hi.push_back(bi.upper()(static_cast<Eigen::Index>(l)));
  }
  for (std::size_t l = 0; l < n; ++l) {
    lo.push_back(bj.lower()(static_cast<Eigen::Index>(l)));
    hi.push_back(bj.upper()(static_cast<Eigen::Index>(l)));
  }
  auto test = [&](const std::vector<double>& p) {
    return consistent_exact(i, j, std::vector<double>(p.begin(), p.begin() + static_cast<long>(n)),
                            std::vector<double>(p.begin() + static_cast<long>(n), p.end()));
  };
  const std::size_t d = 2 * n;
  std::vector<double> p(d);
  for (std::size_t c = 0; c < (std::size_t{1} << d); ++c) {
    for (std::size_t l = 0; l < d; ++l) p[l] = (c >> l) & 1 ? hi[l] : lo[l];
    if (!test(p)) return false;
  }
  for (int q = 0; q < random_points; ++q) {
    for (std::size_t l = 0; l < d; ++l) p[l] = std::uniform_real_distribution<double>(lo[l], hi[l])(rng);
    if (!test(p)) return false;
  }
  return true;
}

/// The tallies of a measurement.
struct Tally {
  int pairs = 0;
  int true_products = 0, products_found = 0;
  double true_share = 0.0, found_share = 0.0;  ///< sums over the true product pairs
  int unsound = 0;             ///< a box, a verdict or a witness the truth contradicts
  int product_not_true = 0;    ///< reported Product where the truth (grid) is not one: class (d)
  int point_checks = 0;
  int truth_empty = 0, truth_not_product = 0;
  std::map<std::string, int> missed;  ///< the true product pairs not found, by class
};

/// The class of a true product pair that analyse_pair did not find (docs/reach.md).
inline std::string miss_class(const PairAnalysis& pa) {
  if (pa.shape == ProductShape::NotProduct) return "reported not-product";
  if (pa.verdict == Consistency::NotConsistent) return "reported empty";
  if (pa.explanation.set == DecidingSet::X_from) return "X_i not shown";
  if (pa.verdict == Consistency::Consistent) return "consistent points, no product box";
  if (pa.explanation.set == DecidingSet::Horizon) return "horizon";
  return "no consistent grid pair";
}

/// Analyses every ordered pair of the library and compares it with the truth.
inline void measure(const std::vector<Mode>& lib, Tally& t, std::mt19937_64& rng, int grid, bool verbose) {
  std::vector<SetpointMode> modes;
  for (std::size_t q = 0; q < lib.size(); ++q) modes.push_back(setpoint_mode(lib[q], fmt::format("m{}", q)));
  for (std::size_t a = 0; a < lib.size(); ++a) {
    const ModeTube tube = mode_tube(modes[a]);
    for (std::size_t b = 0; b < lib.size(); ++b) {
      const Mode &i = lib[a], &j = lib[b];
      ++t.pairs;
      const GridTruth truth = grid_truth(i, j, grid);
      PairOptions po;
      po.keep_table = true;
      const PairAnalysis pa = analyse_pair(modes[a], modes[b], tube, po);
      const bool found = pa.verdict == Consistency::Consistent && pa.shape == ProductShape::Product;
      if (found) {
        if (!contains(modes[a].references, *pa.from_refs).holds() || !contains(modes[b].references, *pa.to_refs).holds() ||
            !box_inside_truth(i, j, *pa.from_refs, *pa.to_refs, rng, 24)) {
          ++t.unsound;
          if (verbose) std::printf("UNSOUND box %zu->%zu: %s\n", a, b, pa.reason.c_str());
        }
        if (!truth.product && !truth.empty) {
          ++t.product_not_true;
          if (verbose)
            std::printf("product, truth not: %zu->%zu share %.3f box %.3f: %s\n", a, b, truth.share,
                        volume(*pa.from_refs) * volume(*pa.to_refs) / (volume(modes[a].references) * volume(modes[b].references)),
                        pa.reason.c_str());
        }
      }
      if (pa.verdict == Consistency::NotConsistent && !truth.empty &&
          consistent_exact(i, j, truth.some_ri, truth.some_rj)) {
        ++t.unsound;
        if (verbose) std::printf("UNSOUND empty %zu->%zu: %s\n", a, b, pa.reason.c_str());
      }
      if (pa.shape == ProductShape::NotProduct) {
        const auto& e = pa.explanation;
        if (e.from_ref_lower.size() == i.n() && e.to_ref_lower.size() == i.n() &&
            consistent_exact(i, j, e.from_ref_lower, e.to_ref_lower)) {
          ++t.unsound;
          if (verbose) std::printf("UNSOUND not-product witness %zu->%zu: %s\n", a, b, pa.reason.c_str());
        }
      }
      // Per-point verdicts at a few random pairs.
      for (int q = 0; q < 3; ++q) {
        std::vector<double> ri, rj;
        Eigen::VectorXd vi(static_cast<Eigen::Index>(i.n())), vj(static_cast<Eigen::Index>(i.n()));
        for (std::size_t l = 0; l < i.n(); ++l) {
          const auto L = static_cast<Eigen::Index>(l);
          vi(L) = std::uniform_real_distribution<double>(i.r_lo[l], i.r_hi[l])(rng);
          vj(L) = std::uniform_real_distribution<double>(j.r_lo[l], j.r_hi[l])(rng);
          ri.push_back(vi(L));
          rj.push_back(vj(L));
        }
        if (!contains(modes[a].references, vi).holds() || !contains(modes[b].references, vj).holds()) continue;
        const auto r = consistent_switch(modes[a], modes[b], vi, vj, tube);
        if (r.verdict == Consistency::Unknown) continue;
        ++t.point_checks;
        if ((r.verdict == Consistency::Consistent) != consistent_exact(i, j, ri, rj)) {
          ++t.unsound;
          if (verbose) std::printf("UNSOUND point %zu->%zu: %s\n", a, b, r.reason.c_str());
        }
      }
      if (truth.empty) ++t.truth_empty;
      else if (!truth.product) ++t.truth_not_product;
      if (!truth.product) continue;
      ++t.true_products;
      t.true_share += truth.share;
      if (found) {
        ++t.products_found;
        const double whole = volume(modes[a].references) * volume(modes[b].references);
        t.found_share += volume(*pa.from_refs) * volume(*pa.to_refs) / whole;
      } else {
        const std::string c = miss_class(pa);
        ++t.missed[c];
        if (verbose) {
          std::printf("miss %zu->%zu [%s] share %.3f: %s\n", a, b, c.c_str(), truth.share, pa.reason.c_str());
          for (const Mode* md : {&i, &j})
            std::printf("   k %s moving %d S %s (%s) X %s (%s) R %s (%s)\n", fmt::format("{}", fmt::join(md->k, ",")).c_str(),
                        md->moving ? 1 : 0,
                        fmt::format("[{}]..[{}]", fmt::join(md->s_lo, ","), fmt::join(md->s_hi, ",")).c_str(),
                        md->s_closed ? "closed" : "open",
                        fmt::format("[{}]..[{}]", fmt::join(md->x_lo, ","), fmt::join(md->x_hi, ",")).c_str(),
                        md->x_closed ? "closed" : "open",
                        fmt::format("[{}]..[{}]", fmt::join(md->r_lo, ","), fmt::join(md->r_hi, ",")).c_str(),
                        md->r_closed ? "closed" : "open");
        }
      }
    }
  }
}

}  // namespace first_order
