// regulator_mode (linear_plant.hpp): closed loop, equilibrium check, sound rounding.

#include <switchyard/model/linear_plant.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace switchyard::model {

namespace {

using Index = Eigen::Index;

std::string state_label(const reach::SetpointMode& m, Index c) {
  if (static_cast<std::size_t>(c) < m.state_names.size()) return m.state_names[static_cast<std::size_t>(c)];
  return fmt::format("x[{}]", c);
}

void require_shape(const Eigen::MatrixXd& M, Index rows, Index cols, const std::string& field, const std::string& what) {
  if (M.rows() != rows || M.cols() != cols)
    throw PlantError(field, fmt::format("expected {} as a {} x {} matrix, found {} x {}", what, rows, cols, M.rows(), M.cols()));
  if (!M.allFinite()) throw PlantError(field, fmt::format("expected finite entries in {} (no NaN or infinity)", what));
}

bool is_exact_zero(const Interval& x) { return x.lower() == 0.0 && x.upper() == 0.0; }

// Exact − stored, enclosed: [x] − s.
Interval excess(const Interval& x, double s) { return x - Interval(s); }

double abs_bound(const Interval& x) { return std::max(std::abs(x.lower()), std::abs(x.upper())); }

// The enclosure of row i of M·v (interval arithmetic, exact inputs).
Interval row_times(const Eigen::MatrixXd& M, Index i, const Eigen::VectorXd& v) {
  Interval s(0.0);
  for (Index j = 0; j < M.cols(); ++j)
    if (M(i, j) != 0.0 && v(j) != 0.0) s += Interval(M(i, j)) * Interval(v(j));
  return s;
}

FeedForward solve_feedforward(const LinearPlant& p, const reach::SetpointMode& s) {
  const auto& T = s.tracked;
  const Index k = static_cast<Index>(T.size());
  const Index mu = p.B.cols();
  const Index m = s.reference_dim();
  Eigen::MatrixXd BT(k, mu), AT(k, p.A.cols());
  for (Index i = 0; i < k; ++i) BT.row(i) = p.B.row(T[static_cast<std::size_t>(i)]), AT.row(i) = p.A.row(T[static_cast<std::size_t>(i)]);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(BT);
  FeedForward ff;
  ff.offset = mu == 0 ? Eigen::VectorXd::Zero(0) : Eigen::VectorXd(cod.solve(-(AT * s.equilibrium_offset)));
  ff.map = mu == 0 ? Eigen::MatrixXd::Zero(0, m) : Eigen::MatrixXd(cod.solve(-(AT * s.equilibrium_map)));
  return ff;
}

// c(r) = A_T x*(r) + B_T u*(r) enclosed as c0 + C r (rows over tracked), and whether x* is an
// equilibrium in the sense of a relative residual of at most 1e-9.
struct Residual {
  IntervalVector c0;
  IntervalMatrix C;
};

Residual equilibrium_residual(const LinearPlant& p, const FeedForward& ff, const reach::SetpointMode& s) {
  const auto& T = s.tracked;
  const Index k = static_cast<Index>(T.size());
  const Index m = s.reference_dim();
  Residual r{IntervalVector(k), IntervalMatrix(k, m)};
  for (Index i = 0; i < k; ++i) {
    const Index xi = T[static_cast<std::size_t>(i)];
    r.c0(i) = row_times(p.A, xi, s.equilibrium_offset) + row_times(p.B, xi, ff.offset);
    double scale = (p.A.row(xi).cwiseAbs() * s.equilibrium_offset.cwiseAbs()).sum() + (p.B.row(xi).cwiseAbs() * ff.offset.cwiseAbs()).sum();
    auto check = [&](const Interval& v, double sc, const std::string& what) {
      // A true equilibrium leaves only rounding (a few ulps of the terms' magnitude sc).
      if (abs_bound(v) > 1e-9 * sc)
        throw PlantError("equilibrium",
                         fmt::format("expected x*(r) to be an equilibrium of the plant under the feed-forward u*(r), but "
                                     "row {} of A x* + B u* ({}) is {:.6g} (relative to {:.3g}); {}",
                                     state_label(s, xi), what, mid(v), sc,
                                     "give an equilibrium map on the plant's equilibrium manifold, or a feed-forward that holds it"));
    };
    check(r.c0(i), scale, "the offset part");
    for (Index j = 0; j < m; ++j) {
      r.C(i, j) = row_times(p.A, xi, s.equilibrium_map.col(j)) + row_times(p.B, xi, ff.map.col(j));
      scale = (p.A.row(xi).cwiseAbs() * s.equilibrium_map.col(j).cwiseAbs()).sum() + (p.B.row(xi).cwiseAbs() * ff.map.col(j).cwiseAbs()).sum();
      check(r.C(i, j), scale, fmt::format("the part multiplying r[{}]", j));
    }
  }
  return r;
}

void check_inputs(const LinearPlant& p, const StateFeedback& g, const reach::SetpointMode& s) {
  const Index n = s.state_dim();
  if (n < 1) throw PlantError("mode", "expected an equilibrium offset with n >= 1 entries");
  if (s.dynamics.A.size() != 0 || s.dynamics.B.size() != 0 || !s.dynamics.disturbance.empty())
    throw PlantError("mode", "expected the mode's dynamics empty: they are what regulator_mode computes");
  require_shape(p.A, n, n, "A", "the plant matrix A");
  if (p.B.rows() != n || p.B.cols() < 1) throw PlantError("B", fmt::format("expected the input matrix B as a {} x m_u matrix, m_u >= 1, found {} x {}", n, p.B.rows(), p.B.cols()));
  require_shape(p.B, n, p.B.cols(), "B", "the input matrix B");
  require_shape(g.K, p.B.cols(), n, "K", "the gain K (u = u* - K (x - x*))");
  const Index d = p.E.size() == 0 && p.E.rows() == 0 ? 0 : p.E.cols();
  if (d > 0 || p.E.rows() != 0) require_shape(p.E, n, d, "E", "the disturbance input E");
  if (d == 0 && !p.disturbance.empty()) throw PlantError("E", "expected a disturbance input E (n x d) with disturbance pieces");
  for (std::size_t q = 0; q < p.disturbance.size(); ++q)
    if (p.disturbance[q].set.dim() != d)
      throw PlantError("disturbance", fmt::format("expected piece {} in R^{} (the columns of E), found R^{}", q, d, p.disturbance[q].set.dim()));
  if (s.equilibrium_map.rows() != n) throw PlantError("equilibrium", fmt::format("expected the equilibrium map with {} rows", n));
  for (Index c : s.tracked)
    if (c < 0 || c >= n) throw PlantError("tracked", fmt::format("expected tracked coordinates in [0, {}), found {}", n, c));
  if (s.tracked.empty()) throw PlantError("tracked", "expected at least one tracked coordinate");
  if (g.feedforward) {
    require_shape(g.feedforward->offset, p.B.cols(), 1, "feedforward", "the feed-forward offset u0");
    require_shape(g.feedforward->map, p.B.cols(), s.reference_dim(), "feedforward", "the feed-forward map U");
  }
}

}  // namespace

LinearRegulator regulator_mode(const LinearPlant& plant, const StateFeedback& gain, const reach::SetpointMode& sets,
                               const FixedPointOptions& rounding) {
  check_inputs(plant, gain, sets);
  const Index n = sets.state_dim();
  const auto& T = sets.tracked;
  const Index k = static_cast<Index>(T.size());
  const Index m = sets.reference_dim();
  LinearRegulator out{sets, {}, {}, {}, 0.0, 0.0, std::nullopt, {}};
  out.closed_loop = plant.A - plant.B * gain.K;
  std::vector<bool> tracked(static_cast<std::size_t>(n), false);
  for (Index c : T) tracked[static_cast<std::size_t>(c)] = true;

  // The exact closed loop, enclosed; the stored one is out.closed_loop.
  IntervalMatrix delta(k, k);  // exact − stored over T × T
  for (Index a = 0; a < k; ++a) {
    const Index i = T[static_cast<std::size_t>(a)];
    for (Index j = 0; j < n; ++j) {
      Interval v(plant.A(i, j));
      for (Index l = 0; l < plant.B.cols(); ++l)
        if (plant.B(i, l) != 0.0 && gain.K(l, j) != 0.0) v -= Interval(plant.B(i, l)) * Interval(gain.K(l, j));
      if (!tracked[static_cast<std::size_t>(j)]) {
        if (!is_exact_zero(v))
          throw PlantError("K", fmt::format("expected the tracked rows of A - BK not to depend on the free coordinate {} "
                                            "(entry ({}, {}) is {:.6g}{}): track {} too, or change K",
                                            state_label(sets, j), state_label(sets, i), state_label(sets, j), mid(v),
                                            v.lower() <= 0.0 && v.upper() >= 0.0 ? ", not provably 0 after rounding" : "",
                                            state_label(sets, j)));
        continue;
      }
      const auto b = std::find(T.begin(), T.end(), j) - T.begin();
      delta(a, b) = excess(v, out.closed_loop(i, j));
      out.closed_loop_rounding = std::max(out.closed_loop_rounding, abs_bound(delta(a, b)));
    }
  }
  Eigen::MatrixXd Acl(k, k);
  for (Index a = 0; a < k; ++a)
    for (Index b = 0; b < k; ++b) Acl(a, b) = out.closed_loop(T[static_cast<std::size_t>(a)], T[static_cast<std::size_t>(b)]);
  out.hurwitz = reach::prove_hurwitz(Acl);
  if (!out.hurwitz.proven())
    throw PlantError("K", fmt::format("expected A - BK over the tracked coordinates to be Hurwitz; {}",
                                      reach::hurwitz_failure_message(out.hurwitz)));

  out.feedforward = gain.feedforward ? *gain.feedforward : solve_feedforward(plant, sets);
  const Residual res = equilibrium_residual(plant, out.feedforward, sets);

  const Index d = plant.E.rows() == 0 ? 0 : plant.E.cols();
  Eigen::MatrixXd ET(k, d);
  for (Index a = 0; a < k; ++a) ET.row(a) = plant.E.row(T[static_cast<std::size_t>(a)]);
  reach::SetpointMode base = sets;
  base.dynamics = reach::ErrorDynamics{Acl, ET, plant.disturbance};
  try {
    reach::validate(base);
  } catch (const std::invalid_argument& e) {
    throw PlantError("mode", e.what());
  }

  // Rows with something to bound: δ ≠ 0 somewhere in the row, or c(r) ≠ 0.
  std::vector<Index> rows;
  for (Index a = 0; a < k; ++a) {
    bool inexact = !is_exact_zero(res.c0(a));
    for (Index b = 0; b < k; ++b) inexact = inexact || !is_exact_zero(delta(a, b));
    for (Index j = 0; j < m; ++j) {
      if (is_exact_zero(res.C(a, j))) continue;
      inexact = true;
      if (!std::isfinite(sets.references.lower()(j)) || !std::isfinite(sets.references.upper()(j)))
        throw PlantError("equilibrium",
                         fmt::format("the equilibrium residual of row {} depends on r[{}] (rounding of A x* + B u*: {:.3g} r[{}]), "
                                     "which R_i leaves unbounded: bound R_i, or give an equilibrium map and feed-forward that are "
                                     "exact in double",
                                     state_label(sets, T[static_cast<std::size_t>(a)]), j, abs_bound(res.C(a, j)), j));
    }
    if (inexact) rows.push_back(a);
  }
  // c(R_i): the equilibrium residual over the reference box.
  IntervalVector cR(k);
  for (Index a = 0; a < k; ++a) {
    cR(a) = res.c0(a);
    for (Index j = 0; j < m; ++j)
      if (!is_exact_zero(res.C(a, j))) cR(a) += res.C(a, j) * Interval(sets.references.lower()(j), sets.references.upper()(j));
    out.equilibrium_residual = std::max(out.equilibrium_residual, abs_bound(cR(a)));
  }

  const std::string names = [&] {
    std::string s;
    for (Index c : T) s += (s.empty() ? "" : ", ") + state_label(sets, c);
    return s;
  }();
  out.report = fmt::format("closed loop A - BK over the tracked coordinates [{}] ({} x {}): Hurwitz proven ({}; spectral abscissa "
                           "about {:.4g})\n",
                           names, k, k, out.hurwitz.reason, out.hurwitz.abscissa_estimate);
  auto matrix_text = [](const Eigen::MatrixXd& M) {
    std::string t;
    for (Index a = 0; a < M.rows(); ++a) {
      std::string r;
      for (Index b = 0; b < M.cols(); ++b) r += fmt::format("{}{:.6g}", b == 0 ? "" : ", ", M(a, b) + 0.0);  // + 0.0: no "-0"
      t += fmt::format("{}[{}]", a == 0 ? "" : ", ", r);
    }
    return "[" + t + "]";
  };
  out.report += fmt::format("error dynamics A = (A - BK)_TT = {}\n", matrix_text(Acl));
  out.report += fmt::format("feed-forward u*(r) = u0 + U r {}: u0 = {}, U = {}\n", gain.feedforward ? "as given" : "computed (minimum norm)",
                            matrix_text(out.feedforward.offset.transpose()), matrix_text(out.feedforward.map));
  out.report += fmt::format("disturbance: B = E over the tracked rows ({} x {}), {} piece(s)\n", k, d, plant.disturbance.size());
  if (rows.empty()) {
    out.report += "A - BK and the equilibrium x*(r) are exact in double: no rounding term\n";
    out.mode = std::move(base);
    return out;
  }
  const RemainderFunction g = [&](const IntervalVector& omega) {
    IntervalVector w(static_cast<Index>(rows.size()));
    for (std::size_t q = 0; q < rows.size(); ++q) {
      const Index a = rows[q];
      Interval v = cR(a);
      for (Index b = 0; b < k; ++b)
        if (!is_exact_zero(delta(a, b))) v += delta(a, b) * omega(b);
      w(static_cast<Index>(q)) = v;
    }
    return w;
  };
  RemainderBound rb = [&] {
    try {
      return bound_remainder(base, rows, g, rounding);
    } catch (const std::invalid_argument& e) {
      throw PlantError("plant", fmt::format("the rounding of A - BK (up to {:.3g}) and of the equilibrium (up to {:.3g}) could "
                                            "not be bounded: {}",
                                            out.closed_loop_rounding, out.equilibrium_residual, e.what()));
    }
  }();
  if (!rb.proven)
    throw PlantError("plant", fmt::format("the rounding of A - BK (up to {:.3g}) could not be bounded: {}", out.closed_loop_rounding, rb.report));
  out.report += fmt::format("rounding: A - BK inexact in double by up to {:.3g}, equilibrium residual up to {:.3g}; bounded as {} "
                            "extra disturbance column(s): {}\n",
                            out.closed_loop_rounding, out.equilibrium_residual, rows.size(), rb.report);
  out.mode = rb.mode;
  out.rounding = std::move(rb);
  return out;
}

}  // namespace switchyard::model
