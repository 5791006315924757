#include <switchyard/helicopter/controller.hpp>

#include <stdexcept>

namespace switchyard::helicopter {

std::string mode_name(ModeKind kind) {
  switch (kind) {
    case ModeKind::Hover: return "hover";
    case ModeKind::Cruise: return "cruise";
    case ModeKind::Ascend: return "ascend";
    case ModeKind::Descend: return "descend";
  }
  throw std::invalid_argument("mode_name: unknown ModeKind");
}

std::string mode_label(ModeKind kind) {
  switch (kind) {
    case ModeKind::Hover: return "q1";
    case ModeKind::Cruise: return "q2";
    case ModeKind::Ascend: return "q3";
    case ModeKind::Descend: return "q4";
  }
  throw std::invalid_argument("mode_label: unknown ModeKind");
}

Eigen::Matrix<double, kStateDim, 1> Controller::equilibrium(const std::array<double, 2>& r) const {
  Eigen::Matrix<double, kStateDim, 1> x = Eigen::Matrix<double, kStateDim, 1>::Zero();
  x(THRUST) = params.hover_thrust();
  if (tracks_position(kind)) {
    x(PX) = r[0];
    x(PZ) = r[1];
  } else {
    x(VX) = r[0];
    x(VZ) = r[1];
  }
  return x;
}

namespace {

// Real coefficients c_0 .. c_{n-1} of the monic polynomial with the given roots:
// s^n + c_{n-1} s^{n-1} + ... + c_0.
Eigen::VectorXd monic_coefficients(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> c{1.0};  // c[k] = coefficient of s^k
  for (const auto& z : roots) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= z * c[k];
    }
    c = next;
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(roots.size()));
  for (std::size_t k = 0; k < roots.size(); ++k) out(static_cast<Eigen::Index>(k)) = c[k].real();
  return out;
}

// Ackermann: K = e_nᵀ C⁻¹ α(A) so that eig(A - B K) = roots.
Eigen::RowVectorXd ackermann(const Eigen::MatrixXd& A, const Eigen::VectorXd& B,
                             const std::vector<std::complex<double>>& roots) {
  const Eigen::Index n = A.rows();
  if (static_cast<Eigen::Index>(roots.size()) != n) throw std::invalid_argument("ackermann: need n poles");
  Eigen::MatrixXd C(n, n);
  Eigen::VectorXd col = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    C.col(k) = col;
    col = A * col;
  }
  const Eigen::VectorXd a = monic_coefficients(roots);
  Eigen::MatrixXd alpha = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    alpha += a(k) * Ak;
    Ak = Ak * A;
  }
  alpha += Ak;  // A^n
  Eigen::RowVectorXd en = Eigen::RowVectorXd::Zero(n);
  en(n - 1) = 1.0;
  const Eigen::MatrixXd Cinv = C.fullPivLu().inverse();
  return en * Cinv * alpha;
}

std::vector<std::complex<double>> outer_poles(ModeKind kind, const Design& d) {
  if (tracks_position(kind)) {
    const double re = -d.hover_zeta * d.hover_omega;
    const double im = d.hover_omega * std::sqrt(std::max(0.0, 1.0 - d.hover_zeta * d.hover_zeta));
    if (im == 0.0) return {re, re};
    return {{re, im}, {re, -im}};
  }
  return {-d.velocity_rate};
}

void check_design(const Design& d) {
  const bool ok = d.hover_omega > 0 && d.hover_zeta > 0 && d.velocity_rate > 0 && d.thrust_rate > 0 &&
                  d.pitch_rates[0] > 0 && d.pitch_rates[1] > 0 && d.pitch_rates[2] > 0 &&
                  d.climb_pitch_rates[0] > 0 && d.climb_pitch_rates[1] > 0 && d.climb_pitch_rates[2] > 0;
  if (!ok) throw std::invalid_argument("helicopter::Design: every rate, frequency and damping must be > 0");
}

}  // namespace

std::vector<std::complex<double>> design_poles(ModeKind kind, const Design& design) {
  std::vector<std::complex<double>> p = outer_poles(kind, design);
  for (double r : design.attitude_rates(kind)) p.emplace_back(-r);
  for (const auto& z : outer_poles(kind, design)) p.push_back(z);
  p.emplace_back(-design.thrust_rate);
  return p;
}

Controller make_controller(ModeKind kind, const Design& design, const Parameters& params) {
  check_design(design);
  Controller c;
  c.kind = kind;
  c.params = params;
  c.design = design;
  const double g = params.g;
  const double b = params.pitch_gain();
  const bool pos = tracks_position(kind);
  // x-chain: [p_x,] v_x, θ, θ̇, a_M ; input ȧ_M.
  {
    std::vector<Eigen::Index> idx;
    if (pos) idx.push_back(PX);
    idx.insert(idx.end(), {VX, THETA, OMEGA, TILT});
    const Eigen::Index n = static_cast<Eigen::Index>(idx.size());
    const Eigen::Index o = pos ? 1 : 0;  // offset of v_x
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    if (pos) A(0, 1) = 1.0;
    A(o, o + 1) = -g;      // v̇_x = -g θ - g a_M
    A(o, o + 3) = -g;
    A(o + 1, o + 2) = 1.0; // θ̇ = ω
    A(o + 2, o + 3) = b;   // ω̇ = b a_M
    Eigen::VectorXd B = Eigen::VectorXd::Zero(n);
    B(n - 1) = 1.0;
    std::vector<std::complex<double>> roots = outer_poles(kind, design);
    for (double r : design.attitude_rates(kind)) roots.emplace_back(-r);
    const Eigen::RowVectorXd k = ackermann(A, B, roots);
    for (Eigen::Index j = 0; j < n; ++j) c.K(1, idx[static_cast<std::size_t>(j)]) = k(j);
  }
  // z-chain: [p_z,] v_z, T_M - m g ; input Ṫ_M.
  {
    std::vector<Eigen::Index> idx;
    if (pos) idx.push_back(PZ);
    idx.insert(idx.end(), {VZ, THRUST});
    const Eigen::Index n = static_cast<Eigen::Index>(idx.size());
    const Eigen::Index o = pos ? 1 : 0;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    if (pos) A(0, 1) = 1.0;
    A(o, o + 1) = -1.0 / params.m;
    Eigen::VectorXd B = Eigen::VectorXd::Zero(n);
    B(n - 1) = 1.0;
    std::vector<std::complex<double>> roots = outer_poles(kind, design);
    roots.emplace_back(-design.thrust_rate);
    const Eigen::RowVectorXd k = ackermann(A, B, roots);
    for (Eigen::Index j = 0; j < n; ++j) c.K(0, idx[static_cast<std::size_t>(j)]) = k(j);
  }
  return c;
}

Eigen::Matrix<double, kStateDim, kStateDim> linearisation(const Controller& c) {
  using D = ad::Dual<double, kStateDim>;
  State<D> e;
  for (int j = 0; j < kStateDim; ++j) e[static_cast<std::size_t>(j)] = D::variable(0.0, j);
  const State<D> f = c.error_dynamics(e);
  Eigen::Matrix<double, kStateDim, kStateDim> A;
  for (Eigen::Index i = 0; i < kStateDim; ++i)
    for (Eigen::Index j = 0; j < kStateDim; ++j)
      A(i, j) = f[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
  return A;
}

}  // namespace switchyard::helicopter
