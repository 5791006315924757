#include <switchyard/helicopter/remainder.hpp>

#include <stdexcept>

namespace switchyard::helicopter {

namespace {

using I = Interval;
using D1 = ad::Dual<I, kStateDim>;
using D2 = ad::Dual<D1, kStateDim>;

void check(const std::vector<Eigen::Index>& tracked, const IntervalVector& omega) {
  if (static_cast<Eigen::Index>(tracked.size()) != omega.size())
    throw std::invalid_argument("remainder_bound: omega must have one interval per tracked coordinate");
  for (Eigen::Index t : tracked)
    if (t < 0 || t >= kStateDim) throw std::invalid_argument("remainder_bound: tracked index out of [0, 8)");
}

// hull(Ω ∪ {0}) spread over the full state (free coordinates 0).
std::array<I, kStateDim> full_box(const std::vector<Eigen::Index>& tracked, const IntervalVector& omega,
                                  bool with_zero) {
  std::array<I, kStateDim> b;
  b.fill(I(0.0));
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const I w = omega(static_cast<Eigen::Index>(k));
    b[static_cast<std::size_t>(tracked[k])] = with_zero ? hull(w, I(0.0)) : w;
  }
  return b;
}

}  // namespace

IntervalMatrix jacobian_enclosure(const Controller& c, const std::vector<Eigen::Index>& tracked,
                                  const IntervalVector& omega) {
  check(tracked, omega);
  const auto box = full_box(tracked, omega, true);
  State<D1> e;
  for (int j = 0; j < kStateDim; ++j) e[static_cast<std::size_t>(j)] = D1::variable(box[static_cast<std::size_t>(j)], j);
  const State<D1> f = c.error_dynamics(e);
  IntervalMatrix J(kStateDim, kStateDim);
  for (Eigen::Index i = 0; i < kStateDim; ++i)
    for (Eigen::Index j = 0; j < kStateDim; ++j) J(i, j) = f[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
  return J;
}

IntervalVector remainder_bound(const Controller& c, const std::vector<Eigen::Index>& tracked,
                               const IntervalVector& omega) {
  check(tracked, omega);
  const Eigen::Matrix<double, kStateDim, kStateDim> A = linearisation(c);
  const auto e_box = full_box(tracked, omega, false);  // e ∈ Ω
  // [J(0)] - A: rounding of A.
  IntervalMatrix J0;
  {
    IntervalVector zero = IntervalVector::Constant(omega.size(), I(0.0));
    J0 = jacobian_enclosure(c, tracked, zero);
  }
  // First order: J over hull(Ω ∪ 0).
  const IntervalMatrix J = jacobian_enclosure(c, tracked, omega);
  // Second order: Hessians over hull(Ω ∪ 0).
  const auto box = full_box(tracked, omega, true);
  State<D2> e2;
  for (int j = 0; j < kStateDim; ++j) {
    const std::size_t sj = static_cast<std::size_t>(j);
    D2 v(D1::variable(box[sj], j), 0);  // outer value: the inner variable
    v.d[sj] = D1(I(1.0), 0);            // outer direction j
    e2[sj] = v;
  }
  const State<D2> f2 = c.error_dynamics(e2);

  IntervalVector out(static_cast<Eigen::Index>(tracked.size()));
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(tracked[k]);
    const Eigen::Index ii = tracked[k];
    I lin(0.0);   // ([J(0)] - A) e
    I mv(0.0);    // (J(Ω) - A) e
    for (std::size_t j = 0; j < kStateDim; ++j) {
      const Eigen::Index jj = static_cast<Eigen::Index>(j);
      if (e_box[j].lower() == 0.0 && e_box[j].upper() == 0.0) continue;
      lin += (J0(ii, jj) - A(ii, jj)) * e_box[j];
      mv += (J(ii, jj) - A(ii, jj)) * e_box[j];
    }
    I quad(0.0);  // ½ Σ_jk H_jk e_j e_k
    for (std::size_t j = 0; j < kStateDim; ++j) {
      if (e_box[j].lower() == 0.0 && e_box[j].upper() == 0.0) continue;
      // H_jj: d/d(outer j) of d/d(inner j)
      const I hjj = f2[i].d[j].d[j];
      quad += I(0.5) * hjj * boost::numeric::square(e_box[j]);
      for (std::size_t l = j + 1; l < kStateDim; ++l) {
        if (e_box[l].lower() == 0.0 && e_box[l].upper() == 0.0) continue;
        const I hjl = f2[i].d[j].d[l];  // ∂²f_i/∂e_j∂e_l (symmetric)
        quad += hjl * (e_box[j] * e_box[l]);
      }
    }
    const I lagrange = quad + lin;
    I r;
    if (boost::numeric::overlap(lagrange, mv)) {
      r = boost::numeric::intersect(lagrange, mv);
    } else {
      // Both enclose g_i(Ω), so they overlap in exact arithmetic; keep the hull to stay safe.
      r = hull(lagrange, mv);
    }
    out(static_cast<Eigen::Index>(k)) = r;
  }
  return out;
}

}  // namespace switchyard::helicopter
