#include "lp_detail.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace switchyard::detail {

std::optional<StLp> solve_st_lp(const Zonotope& outer, const Zonotope& inner) {
  const Eigen::Index n = outer.dim(), my = outer.num_generators(), mx = inner.num_generators();
  // The LP is invariant under a common scaling of G_y, G_x and c_x - c_y (Gamma, beta and t do
  // not change). Scale by a power of two to magnitudes <= 1: Clp aborts (assertion) on bounds
  // beyond 1e100, and c_x - c_y could overflow. (Tiny entries may round; the caller verifies the
  // solution against the unscaled data.)
  double big = std::max(outer.generators().cwiseAbs().maxCoeff(), outer.center().cwiseAbs().maxCoeff());
  if (inner.num_generators() > 0) big = std::max(big, inner.generators().cwiseAbs().maxCoeff());
  big = std::max(big, inner.center().cwiseAbs().maxCoeff());
  const int k = big > 0 ? std::ilogb(big) + 1 : 0;
  const Eigen::MatrixXd Gy = outer.generators() * std::ldexp(1.0, -k);
  const Eigen::MatrixXd Gx = inner.generators() * std::ldexp(1.0, -k);
  const Eigen::VectorXd dc = inner.center() * std::ldexp(1.0, -k) - outer.center() * std::ldexp(1.0, -k);
  // Variables: Gamma+_(i,j), Gamma-_(i,j) (i < my, j < mx), beta+_i, beta-_i, t; all >= 0.
  const auto gp = [mx](Eigen::Index i, Eigen::Index j) { return static_cast<int>(2 * (i * mx + j)); };
  const auto bp = [mx, my](Eigen::Index i) { return static_cast<int>(2 * my * mx + 2 * i); };
  const int tvar = static_cast<int>(2 * my * mx + 2 * my);
  const int ncols = tvar + 1;
  // Rows: (r, j) equalities of G_y Gamma = G_x, then the n center rows, then the my norm rows.
  const auto eq = [mx](Eigen::Index r, Eigen::Index j) { return static_cast<int>(r * mx + j); };
  const auto cr = [n, mx](Eigen::Index r) { return static_cast<int>(n * mx + r); };
  const auto nr = [n, mx](Eigen::Index i) { return static_cast<int>(n * mx + n + i); };
  const int nrows = static_cast<int>(n * mx + n + my);

  std::vector<int> ri, ci;
  std::vector<double> v;
  const auto put = [&](int r, int c, double x) {
    if (x != 0) {
      ri.push_back(r);
      ci.push_back(c);
      v.push_back(x);
    }
  };
  for (Eigen::Index i = 0; i < my; ++i) {
    for (Eigen::Index j = 0; j < mx; ++j) {
      for (Eigen::Index r = 0; r < n; ++r) {
        put(eq(r, j), gp(i, j), Gy(r, i));
        put(eq(r, j), gp(i, j) + 1, -Gy(r, i));
      }
      put(nr(i), gp(i, j), 1);
      put(nr(i), gp(i, j) + 1, 1);
    }
    for (Eigen::Index r = 0; r < n; ++r) {
      put(cr(r), bp(i), Gy(r, i));
      put(cr(r), bp(i) + 1, -Gy(r, i));
    }
    put(nr(i), bp(i), 1);
    put(nr(i), bp(i) + 1, 1);
    put(nr(i), tvar, -1);
  }
  const CoinPackedMatrix A(true, ri.data(), ci.data(), v.data(), static_cast<CoinBigIndex>(v.size()));
  std::vector<double> collb(static_cast<std::size_t>(ncols), 0.0), colub(static_cast<std::size_t>(ncols), COIN_DBL_MAX);
  std::vector<double> obj(static_cast<std::size_t>(ncols), 0.0);
  obj[static_cast<std::size_t>(tvar)] = 1;
  std::vector<double> rowlb(static_cast<std::size_t>(nrows)), rowub(static_cast<std::size_t>(nrows));
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index j = 0; j < mx; ++j)
      rowlb[static_cast<std::size_t>(eq(r, j))] = rowub[static_cast<std::size_t>(eq(r, j))] = Gx(r, j);
    const double d = dc(r);
    rowlb[static_cast<std::size_t>(cr(r))] = rowub[static_cast<std::size_t>(cr(r))] = d;
  }
  for (Eigen::Index i = 0; i < my; ++i) {
    rowlb[static_cast<std::size_t>(nr(i))] = -COIN_DBL_MAX;
    rowub[static_cast<std::size_t>(nr(i))] = 0;
  }
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(A, collb.data(), colub.data(), obj.data(), rowlb.data(), rowub.data());
  // A matrix without entries in some rows (zero generators) is fine for Clp.
  model.dual();
  if (model.status() != 0) return std::nullopt;  // infeasible: some G_x or c_x not in span(G_y)
  const double* x = model.primalColumnSolution();
  StLp out{x[tvar], Eigen::MatrixXd(my, mx), Eigen::VectorXd(my), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < my; ++i) {
    for (Eigen::Index j = 0; j < mx; ++j) out.Gamma(i, j) = x[gp(i, j)] - x[gp(i, j) + 1];
    out.beta(i) = x[bp(i)] - x[bp(i) + 1];
  }
  const double* y = model.dualRowSolution();
  for (Eigen::Index r = 0; r < n; ++r) out.center_dual(r) = y[cr(r)];
  return out;
}

}  // namespace switchyard::detail
