#include <switchyard/model/pole_placement_multi.hpp>

#include <switchyard/reach/hurwitz.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace switchyard::model {

namespace {

struct PoleGroup {
  std::complex<double> pole;  ///< real, or the member with positive imaginary part
  int multiplicity = 0;
};

bool same(std::complex<double> a, std::complex<double> b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

/// Distinct poles (conjugate pairs once) with multiplicities; checks finiteness and pairing.
std::vector<PoleGroup> group_poles(const std::vector<std::complex<double>>& poles) {
  std::vector<bool> used(poles.size(), false);
  std::vector<std::complex<double>> reps;  // one per real pole or conjugate pair
  for (std::size_t i = 0; i < poles.size(); ++i) {
    if (!std::isfinite(poles[i].real()) || !std::isfinite(poles[i].imag()))
      throw std::invalid_argument(fmt::format("place_poles_multi: pole {} is not finite", i));
    if (used[i]) continue;
    used[i] = true;
    if (poles[i].imag() == 0.0) {
      reps.push_back(poles[i]);
      continue;
    }
    bool found = false;
    for (std::size_t j = 0; j < poles.size() && !found; ++j)
      if (!used[j] && same(poles[j], std::conj(poles[i]))) used[j] = found = true;
    if (!found)
      throw std::invalid_argument(
          fmt::format("place_poles_multi: pole {} ({} + {}i) has no conjugate partner", i, poles[i].real(), poles[i].imag()));
    reps.emplace_back(poles[i].real(), std::abs(poles[i].imag()));
  }
  std::vector<PoleGroup> groups;
  for (const auto& p : reps) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const PoleGroup& g) { return same(g.pole, p); });
    if (it == groups.end()) groups.push_back({p, 1});
    else ++it->multiplicity;
  }
  return groups;
}

/// The real Λ: per group, min(q, m) Jordan chains of lengths as equal as possible.
Eigen::MatrixXd real_spectrum_matrix(const std::vector<PoleGroup>& groups, Eigen::Index n, Eigen::Index m) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index at = 0;
  for (const auto& g : groups) {
    const int chains = static_cast<int>(std::min<Eigen::Index>(g.multiplicity, m));
    const bool pair = g.pole.imag() != 0.0;
    const Eigen::Index w = pair ? 2 : 1;
    for (int c = 0; c < chains; ++c) {
      const int length = g.multiplicity / chains + (c < g.multiplicity % chains ? 1 : 0);
      for (int k = 0; k < length; ++k) {
        if (pair) {
          L(at, at) = L(at + 1, at + 1) = g.pole.real();
          L(at, at + 1) = g.pole.imag();
          L(at + 1, at) = -g.pole.imag();
        } else {
          L(at, at) = g.pole.real();
        }
        if (k > 0)  // the chain's coupling to the previous block
          for (Eigen::Index d = 0; d < w; ++d) L(at - w + d, at + d) = 1.0;
        at += w;
      }
    }
  }
  return L;
}

double unit_column_condition(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd Y = X;
  for (Eigen::Index j = 0; j < Y.cols(); ++j) {
    const double nrm = Y.col(j).norm();
    if (nrm == 0.0) return std::numeric_limits<double>::infinity();
    Y.col(j) /= nrm;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y);
  const auto& s = svd.singularValues();
  return s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
}

/// The Sylvester operator X -> A X − X Λ as an n² × n² matrix (column-major vec).
Eigen::MatrixXd sylvester_operator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& L) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    M.block(j * n, j * n, n, n) += A;
    for (Eigen::Index k = 0; k < n; ++k)
      if (L(k, j) != 0.0) M.block(j * n, k * n, n, n) -= L(k, j) * Eigen::MatrixXd::Identity(n, n);
  }
  return M;
}

}  // namespace

MultiPlacement place_poles_multi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<std::complex<double>>& poles,
                                 const MultiPlacementOptions& options) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n == 0 || A.cols() != n) throw std::invalid_argument("place_poles_multi: expected a square, non-empty A");
  if (B.rows() != n || m < 1) throw std::invalid_argument(fmt::format("place_poles_multi: expected B with {} rows and at least one column", n));
  if (static_cast<Eigen::Index>(poles.size()) != n)
    throw std::invalid_argument(fmt::format("place_poles_multi: expected {} poles, found {}", n, poles.size()));
  if (!A.allFinite() || !B.allFinite()) throw std::invalid_argument("place_poles_multi: A and B must be finite");
  if (options.tries < 1 || options.refine_steps < 0) throw std::invalid_argument("place_poles_multi: expected tries >= 1, refine_steps >= 0");
  // Controllability: the rank of [B, AB, ..., A^{n-1} B].
  Eigen::MatrixXd C(n, n * m);
  Eigen::MatrixXd P = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    C.middleCols(k * m, m) = P;
    P = A * P;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> csvd(C);
  const auto& cs = csvd.singularValues();
  if (cs(n - 1) <= 1e-10 * cs(0))
    throw std::invalid_argument(fmt::format("place_poles_multi: (A, B) is not controllable (the controllability matrix's smallest "
                                            "singular value is {:.3g} of its largest)", cs(n - 1) / cs(0)));
  const std::vector<PoleGroup> groups = group_poles(poles);
  const Eigen::MatrixXd L = real_spectrum_matrix(groups, n, m);
  // When a pole is an eigenvalue of A the Sylvester operator is singular: then place on
  // A − B K0 for a random K0 instead (K = K0 + G X⁻¹).
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> N(0.0, 1.0);
  auto random = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd R(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) R(i, j) = N(rng);
    return R;
  };
  Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(m, n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  for (int attempt = 0;; ++attempt) {
    lu.compute(sylvester_operator(A - B * K0, L));
    if (lu.rcond() > 1e-12) break;
    if (attempt == 5) throw std::invalid_argument("place_poles_multi: the Sylvester equation stays singular (a pole of A that no feedback moves?)");
    K0 = random(m, n) * (1.0 + A.norm()) / std::sqrt(static_cast<double>(m * n));
  }
  auto solve = [&](const Eigen::MatrixXd& G) {
    const Eigen::MatrixXd rhs = B * G;
    const Eigen::VectorXd x = lu.solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), n * n));
    return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n));
  };
  Eigen::MatrixXd best_G;
  double best = std::numeric_limits<double>::infinity();
  MultiPlacement out;
  for (int t = 0; t < options.tries; ++t) {
    const Eigen::MatrixXd G = random(m, n);
    const double c = unit_column_condition(solve(G));
    if (t == 0) out.first_draw_condition = c;
    if (c < best) {
      best = c;
      best_G = G;
    }
  }
  double sigma = 0.3;
  for (int s = 0; s < options.refine_steps && std::isfinite(best); ++s) {
    const Eigen::MatrixXd G = best_G + sigma * best_G.norm() / std::sqrt(static_cast<double>(m * n)) * random(m, n);
    const double c = unit_column_condition(solve(G));
    if (c < best) {
      best = c;
      best_G = G;
    } else {
      sigma *= 0.9;
    }
  }
  if (!std::isfinite(best) || best > 1e12)
    throw std::invalid_argument("place_poles_multi: no draw of G gave an invertible eigenvector matrix X");
  const Eigen::MatrixXd X = solve(best_G);
  out.K = K0 + best_G * X.inverse();
  out.eigenvector_condition = best;
  // Check the result: the spectrum for poles that are not repeated (repeated ones are sensitive
  // by nature), and the proof of stability.
  bool repeated = false;
  for (const auto& g : groups) repeated = repeated || g.multiplicity > 1;
  if (!repeated) {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A - B * out.K);
    std::vector<bool> hit(poles.size(), false);
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::complex<double> e = es.eigenvalues()(i);
      bool found = false;
      for (std::size_t j = 0; j < poles.size() && !found; ++j)
        if (!hit[j] && std::abs(e - poles[j]) <= 1e-6 * std::max(1.0, std::abs(poles[j]))) hit[j] = found = true;
      if (!found)
        throw std::invalid_argument(fmt::format("place_poles_multi: the placed spectrum misses (eigenvalue {} + {}i; cond X = {:.3g})",
                                                e.real(), e.imag(), best));
    }
  }
  const bool stable = std::all_of(poles.begin(), poles.end(), [](const std::complex<double>& p) { return p.real() < 0.0; });
  if (stable && !reach::prove_hurwitz(A - B * out.K).proven())
    throw std::invalid_argument("place_poles_multi: A - B K is not proven Hurwitz (the placement lost too much to rounding)");
  return out;
}

}  // namespace switchyard::model
