#include <switchyard/helicopter/modes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/helicopter/remainder.hpp>
#include <switchyard/reach/expm.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::helicopter {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Eigen::Index> tracked_of(ModeKind kind) {
  if (tracks_position(kind)) return {PX, VX, PZ, VZ, THETA, OMEGA, THRUST, TILT};
  return {VX, VZ, THETA, OMEGA, THRUST, TILT};
}

Box reference_box(ModeKind kind) {
  switch (kind) {
    case ModeKind::Hover: return Box::unbounded(2);  // R_1 = R²
    case ModeKind::Cruise: return Box(Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, 3));  // our reading
    case ModeKind::Ascend: return Box(Eigen::Vector2d(2, -3), Eigen::Vector2d(4, 0));
    case ModeKind::Descend: return Box(Eigen::Vector2d(2, 0), Eigen::Vector2d(4, 3));
  }
  throw std::invalid_argument("reference_box: unknown ModeKind");
}

double round_up(double x) { return std::nextafter(x, kInf); }

// A box-shaped zonotope that encloses the interval vector (outward).
Zonotope box_zonotope(const IntervalVector& w) {
  const Eigen::Index p = w.size();
  Eigen::VectorXd c(p);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    c(i) = mid(w(i));
    double r;
    {
      RoundUpward up;
      r = std::max(w(i).upper() - c(i), c(i) - w(i).lower());
    }
    G(i, i) = round_up(r);
  }
  return Zonotope(c, G);
}

IntervalVector inflate(const IntervalVector& x, double eta) {
  IntervalVector y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double rad = 0.5 * (x(i).upper() - x(i).lower());
    const double pad = eta * rad + 1e-9;
    y(i) = Interval(std::nextafter(x(i).lower() - pad, -kInf), round_up(x(i).upper() + pad));
  }
  return y;
}

IntervalVector hull(const IntervalVector& a, const IntervalVector& b) {
  IntervalVector h(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) h(i) = switchyard::hull(a(i), b(i));
  return h;
}

bool strictly_inside(const IntervalVector& inner, const IntervalVector& outer) {
  for (Eigen::Index i = 0; i < inner.size(); ++i)
    if (!(inner(i).lower() > outer(i).lower() && inner(i).upper() < outer(i).upper())) return false;
  return true;
}

double max_radius(const IntervalVector& x) {
  double r = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) r = std::max({r, std::abs(x(i).lower()), std::abs(x(i).upper())});
  return r;
}

// Sound bounds for the inter-sample behaviour of the disturbance part V(t) of the tube, for
// t = t_k + τ, τ ∈ [0, δ]: V(t) = Φ(τ) V_k ⊕ ∫_0^τ e^{As} B w ds, so
//   V(t) ⊆ V_k ⊕ box(D |V_k|) ⊕ box(G |w|),  D ≥ sup_τ |Φ(τ) - I| = sup_τ |A Γ(τ)|,  G ≥ ∫_0^δ |e^{As}| ds |B|,
// with ∫_0^δ |e^{As}| ds ≤ Σ_j σ |e^{A jσ}| e^{|A|σ} over 16 sub-steps σ = δ/16 (entrywise,
// upward rounding; |e^{A jσ}| from reach's sound enclosure). This replaces the coarser
// F1 = e^{|A|δ} - I factor of the tube's own segment bound for V, which for the stiff inner
// loop (|A| δ > 1) would feed back into the remainder and make the iteration diverge.
struct SegmentBounds {
  Eigen::MatrixXd D;  // k × k
  Eigen::MatrixXd G;  // k × p
};

SegmentBounds segment_bounds(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double delta) {
  const Eigen::Index k = A.rows();
  constexpr int kSub = 16;
  const double sigma = delta / kSub;
  const Eigen::MatrixXd Esub = Eigen::MatrixXd::Identity(k, k) + reach::abs_exp_remainders(A, sigma).first;
  std::vector<Eigen::MatrixXd> absphi;
  for (int j = 0; j < kSub; ++j) {
    const reach::MatrixEnclosure P = reach::expm_enclosure(A, sigma * j);
    RoundUpward up;
    absphi.push_back((P.mid.cwiseAbs() + P.rad).eval());
  }
  SegmentBounds sb;
  RoundUpward up;
  Eigen::MatrixXd I = Eigen::MatrixXd::Zero(k, k);
  for (const auto& P : absphi) I += (P * Esub) * sigma;
  I *= 1.0 + 1e-12;
  sb.D = A.cwiseAbs() * I;
  sb.D *= 1.0 + 1e-12;
  sb.G = I * B.cwiseAbs();
  sb.G *= 1.0 + 1e-12;
  return sb;
}

// The disturbance part without wrapping: V(t_N) = Σ_{i<N} Φ((N-1-i)δ) ∫_0^δ e^{As} B w ds, so
// |V(t_N)| ≤ Σ_{i<N} |Φ_{N-1-i}| G |w_i| entrywise (|Φ_j| from the tube's sound enclosures of
// Φ(jδ), G from SegmentBounds). With the cumulative sums C_j = Σ_{l<j} |Φ_l| G this costs one
// k × p product per piece and sample. (reach's own V_k is reduced to a fixed order at every
// step; for this stiff closed loop the reduction errors, carried through Φ, grow with every
// step and made the fixed point diverge.)
struct WrappingFreeV {
  std::vector<Eigen::MatrixXd> C;  // C[j], j = 0..K
  // |V(t_N)| bound. Step i (covering [iδ, (i+1)δ)) uses piece q for first[q] <= i < first[q+1];
  // the first two steps of a piece may straddle its start (piece ends and sample times are both
  // rounded) and take the larger |w| of the two pieces.
  Eigen::VectorXd at(std::size_t N, const std::vector<std::size_t>& first,
                     const std::vector<std::vector<double>>& wabs) const {
    const Eigen::Index k = C.front().rows();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(k);
    RoundUpward up;
    auto add = [&](std::size_t a, std::size_t b, const std::vector<double>& w) {
      a = std::min(a, N);
      b = std::min(b, N);
      if (b <= a) return;
      // Σ_{i=a}^{b-1} |Φ_{N-1-i}| G = C[N-a] - C[N-b] (+ slack for the rounding of the sums)
      Eigen::MatrixXd M = C[N - a] - C[N - b];
      M += C[N - a] * 1e-10;
      for (Eigen::Index c = 0; c < M.cols(); ++c) v += M.col(c) * w[static_cast<std::size_t>(c)];
    };
    for (std::size_t q = 0; q < wabs.size(); ++q) {
      std::size_t a = first[q];
      const std::size_t b = q + 1 < wabs.size() ? first[q + 1] : N;
      if (q > 0 && a < b) {
        std::vector<double> w = wabs[q];
        for (std::size_t c = 0; c < w.size(); ++c) w[c] = std::max(w[c], wabs[q - 1][c]);
        const std::size_t s2 = std::min(a + 2, b);
        add(a, s2, w);
        a = s2;
      }
      add(a, b, wabs[q]);
    }
    return v;
  }
};

WrappingFreeV wrapping_free(const reach::ModeTube& linear, const SegmentBounds& sb) {
  WrappingFreeV w;
  const Eigen::Index k = sb.G.rows();
  w.C.reserve(linear.size());
  w.C.push_back(Eigen::MatrixXd::Zero(k, sb.G.cols()));
  RoundUpward up;
  for (std::size_t j = 0; j + 1 < linear.size(); ++j) {
    const Eigen::MatrixXd absP = linear.phi_mid[j].cwiseAbs() + linear.phi_rad[j];
    w.C.push_back(w.C.back() + absP * sb.G);
  }
  return w;
}

// Per piece, the hull of the errors over the segments that touch it; empty optional when none.
// The error on segment k is enclosed by the linear part (the tube without disturbance, whose
// segment enclosure is reach's) plus the disturbance part (wrapping-free bound at both ends of
// the segment, widened by SegmentBounds for the inside).
std::vector<std::optional<IntervalVector>> piece_hulls(const reach::SetpointMode& mode, const reach::ModeTube& linear,
                                                       const WrappingFreeV* wf, const SegmentBounds& sb,
                                                       const std::vector<std::vector<double>>& wabs,
                                                       const std::vector<double>& ends) {
  std::vector<std::optional<IntervalVector>> out(ends.size());
  const std::size_t n = linear.size();
  if (n < 2) return out;
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());
  const double delta = linear.times[1] - linear.times[0];
  // first step index of each piece: the first i with t_i >= previous end (pieces start at 0)
  std::vector<std::size_t> first(ends.size(), 0);
  for (std::size_t q = 1; q < ends.size(); ++q) {
    // step i covers [iδ, (i+1)δ); piece q counts from the step that contains end_{q-1} (or the
    // one before it when end_{q-1} is a sample time up to rounding); at() gives the first two
    // steps of each piece the larger |w| of both pieces.
    const double e = ends[q - 1];
    first[q] = std::isfinite(e) ? static_cast<std::size_t>(std::max(0.0, std::floor(e / delta - 1e-6))) : n;
  }
  const std::vector<std::vector<double>>& w2 = wabs;
  Eigen::VectorXd vprev = wf ? wf->at(0, first, w2) : Eigen::VectorXd::Zero(k);
  for (std::size_t s = 0; s + 1 < n; ++s) {
    const double t0 = linear.times[s];
    const double t1 = linear.times[s + 1];
    IntervalVector h = error_hull(mode, linear, s);
    std::vector<std::size_t> touched;
    {
      double start = 0.0;
      for (std::size_t p = 0; p < ends.size(); ++p) {
        if (t0 <= ends[p] && t1 >= start) touched.push_back(p);
        start = ends[p];
      }
    }
    if (wf) {
      const Eigen::VectorXd vnext = wf->at(s + 1, first, w2);
      Eigen::VectorXd w = Eigen::VectorXd::Zero(sb.G.cols());
      for (std::size_t p : touched)
        for (Eigen::Index c = 0; c < w.size(); ++c) w(c) = std::max(w(c), wabs[p][static_cast<std::size_t>(c)]);
      Eigen::VectorXd pad;
      {
        RoundUpward up;
        // On the segment, V(t) ⊆ V_s ⊕ box(D|V_s|) ⊕ box(G|w|) with |V_s| ≤ vprev; the end
        // point's own bound vnext is included for the sample t_{s+1}.
        pad = vprev + sb.D * vprev;
        if (w.size()) pad += sb.G * w;
        pad = pad.cwiseMax(vnext);
      }
      for (Eigen::Index i = 0; i < k; ++i) h(i) = h(i) + Interval(-pad(i), pad(i));
      vprev = vnext;
    }
    for (std::size_t p : touched) out[p] = out[p] ? hull(*out[p], h) : h;
  }
  return out;
}

std::string format_interval(const Interval& x) { return fmt::format("[{:.3g}, {:.3g}]", x.lower(), x.upper()); }

}  // namespace

std::vector<double> RemainderOptions::default_piece_ends() {
  std::vector<double> e;
  for (int k = 1; k < 20; ++k) e.push_back(0.05 * k);        // 0.05 .. 0.95
  for (int k = 4; k < 20; ++k) e.push_back(0.25 * k);        // 1 .. 4.75
  for (int k = 5; k < 20; ++k) e.push_back(static_cast<double>(k));  // 5 .. 19
  for (double t : {20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 150.0}) e.push_back(t);
  return e;
}

reach::SetpointMode paper_mode_without_remainder(ModeKind kind, const Controller& c, const PaperSets& sets) {
  reach::SetpointMode m{.name = mode_name(kind),
                        .state_names = state_names(),
                        .references = reference_box(kind),
                        .equilibrium_offset = c.equilibrium({0.0, 0.0}),
                        .equilibrium_map = Eigen::MatrixXd::Zero(kStateDim, 2),
                        .tracked = tracked_of(kind),
                        .dynamics = {},
                        .initial_base = ProductSet(kStateDim),
                        .initial_shift = Eigen::MatrixXd::Zero(kStateDim, 2),
                        .constraints = ProductSet(kStateDim)};
  const bool pos = tracks_position(kind);
  m.equilibrium_map(pos ? PX : VX, 0) = 1.0;
  m.equilibrium_map(pos ? PZ : VZ, 1) = 1.0;

  const Eigen::Matrix<double, kStateDim, kStateDim> A8 = linearisation(c);
  const Eigen::Index k = static_cast<Eigen::Index>(m.tracked.size());
  m.dynamics.A.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j)
      m.dynamics.A(i, j) = A8(m.tracked[static_cast<std::size_t>(i)], m.tracked[static_cast<std::size_t>(j)]);
  m.dynamics.B = Eigen::MatrixXd::Zero(k, 0);

  // S_in = B(0, 0.2) over [θ, θ̇, T_M - m g, a_M]: a ball around hover trim.
  Eigen::Vector4d trim(0.0, 0.0, c.params.hover_thrust(), 0.0);
  const Ball s_in(trim, sets.inner_ball, Boundary::Open);
  if (pos) {
    m.initial_base.add({PX, VX}, Ball(Eigen::Vector2d::Zero(), sets.hover_ball, Boundary::Open));
    m.initial_base.add({PZ, VZ}, Ball(Eigen::Vector2d::Zero(), sets.hover_ball, Boundary::Open));
    m.initial_shift = m.equilibrium_map;  // S_1(r_1) is centred at the setpoint
  } else {
    Eigen::Vector2d lo, hi;
    switch (kind) {
      case ModeKind::Cruise: lo << -3.5, -3.5; hi << 3.5, 3.5; break;
      case ModeKind::Ascend: lo << 1.5, -3.5; hi << 4.5, 0.5; break;
      default: lo << 1.5, -0.5; hi << 4.5, 3.5; break;
    }
    m.initial_base.add({VX, VZ}, Box(lo, hi, Boundary::Open));  // fixed: shift 0
  }
  m.initial_base.add({THETA, OMEGA, THRUST, TILT}, s_in);

  // X_i: velocity bounds and θ ∈ (-π/2, π/2). M_PI/2 in double is below π/2: the box we
  // check against is inside the paper's set (conservative).
  Eigen::Vector3d xlo(sets.v_lo, sets.v_lo, -M_PI / 2), xhi(sets.v_hi, sets.v_hi, M_PI / 2);
  if (kind == ModeKind::Ascend) {
    xlo(0) = sets.v_cruise_lo;
    xhi(1) = sets.v_ascend_hi;
  } else if (kind == ModeKind::Descend) {
    xlo(0) = sets.v_cruise_lo;
    xlo(1) = sets.v_descend_lo;
  }
  m.constraints.add({VX, VZ, THETA}, Box(xlo, xhi, Boundary::Open));
  return m;
}

HelicopterMode build_mode(ModeKind kind, const Design& design, const RemainderOptions& options,
                          const PaperSets& sets, const Parameters& params) {
  HelicopterMode hm;
  hm.kind = kind;
  hm.controller = make_controller(kind, design, params);
  hm.mode = paper_mode_without_remainder(kind, hm.controller, sets);
  reach::SetpointMode& mode = hm.mode;
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());

  // Rows of f with a remainder: the plant's v̇_x, v̇_z and θ̈ (the control law is linear).
  std::vector<Eigen::Index> rows_local;  // positions in tracked
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index xi = mode.tracked[static_cast<std::size_t>(i)];
    if (xi == VX || xi == VZ || xi == OMEGA) {
      rows_local.push_back(i);
      hm.remainder_rows.push_back(xi);
    }
  }
  const Eigen::Index p = static_cast<Eigen::Index>(rows_local.size());
  mode.dynamics.B = Eigen::MatrixXd::Zero(k, p);
  for (Eigen::Index c = 0; c < p; ++c) mode.dynamics.B(rows_local[static_cast<std::size_t>(c)], c) = 1.0;

  hm.piece_ends = options.piece_ends.empty() ? RemainderOptions::default_piece_ends() : options.piece_ends;
  hm.piece_ends.push_back(kInf);
  const std::size_t P = hm.piece_ends.size();

  // Remainder over the tracked rows; the rows outside rows_local must be exactly 0.
  auto remainder_pieces = [&](const std::vector<IntervalVector>& omega) {
    std::vector<reach::DisturbancePiece> pieces;
    hm.remainders.assign(P, IntervalVector());
    for (std::size_t q = 0; q < P; ++q) {
      const IntervalVector g = remainder_bound(hm.controller, mode.tracked, omega[q]);
      IntervalVector w(p);
      for (Eigen::Index i = 0, c = 0; i < k; ++i) {
        const bool is_row = c < p && rows_local[static_cast<std::size_t>(c)] == i;
        if (is_row) {
          w(c++) = g(i);
        } else if (g(i).lower() != 0.0 || g(i).upper() != 0.0) {
          throw std::logic_error(fmt::format("build_mode {}: a linear row has remainder {}", mode.name,
                                             format_interval(g(i))));
        }
      }
      hm.remainders[q] = w;
      pieces.push_back({hm.piece_ends[q], box_zonotope(w)});
    }
    return pieces;
  };

  std::ostringstream log;
  // The verification tubes run to a fixed horizon (no early stop), so that the linear tube and
  // the tube with disturbance have the same samples.
  reach::TubeOptions topt = options.tube;
  topt.stop_when_converged = false;
  mode.dynamics.disturbance.clear();
  const reach::ModeTube linear = reach::mode_tube(mode, topt);
  const SegmentBounds sb = segment_bounds(mode.dynamics.A, mode.dynamics.B, topt.step);
  std::vector<std::vector<double>> wabs(P, std::vector<double>(static_cast<std::size_t>(p), 0.0));
  const WrappingFreeV wf = wrapping_free(linear, sb);
  std::vector<std::optional<IntervalVector>> hulls = piece_hulls(mode, linear, nullptr, sb, wabs, hm.piece_ends);
  // Pieces the tube never reached take the last reached piece's region.
  auto fill = [&](std::vector<std::optional<IntervalVector>>& h) {
    std::optional<IntervalVector> last;
    for (auto& x : h) {
      if (x) last = x;
      else if (last) x = last;
    }
    if (!h.front()) throw std::logic_error("build_mode: the tube has no segment");
  };
  fill(hulls);
  std::vector<IntervalVector> omega(P);
  for (std::size_t q = 0; q < P; ++q) omega[q] = inflate(*hulls[q], options.inflation);

  for (int it = 1; it <= options.max_iterations; ++it) {
    hm.iterations = it;
    mode.dynamics.disturbance = remainder_pieces(omega);
    for (std::size_t q = 0; q < P; ++q)
      for (Eigen::Index c = 0; c < p; ++c)
        wabs[q][static_cast<std::size_t>(c)] =
            round_up(std::max(std::abs(hm.remainders[q](c).lower()), std::abs(hm.remainders[q](c).upper())));
    std::vector<std::optional<IntervalVector>> next = piece_hulls(mode, linear, &wf, sb, wabs, hm.piece_ends);
    bool inside = true;
    double biggest = 0;
    for (std::size_t q = 0; q < P; ++q) {
      if (!next[q]) continue;  // not visited by the tube: nothing to verify
      biggest = std::max(biggest, max_radius(*next[q]));
      if (!strictly_inside(*next[q], omega[q])) inside = false;
    }
    if (inside) {
      hm.fixed_point = true;
      break;
    }
    if (!std::isfinite(biggest) || biggest > 1e4) {
      log << fmt::format("the iteration diverged (an error bound reached {:.3g}) at iteration {}. ", biggest, it);
      break;
    }
    fill(next);
    for (std::size_t q = 0; q < P; ++q) omega[q] = hull(omega[q], inflate(*next[q], options.inflation));
  }
  hm.regions = omega;
  hm.tube = reach::mode_tube(mode, options.tube);  // reach's own tube with the final pieces
  hm.verified_until = linear.times.empty() ? 0.0 : linear.times.back();

  double wmax = 0;
  for (const auto& w : hm.remainders) wmax = std::max(wmax, max_radius(w));
  if (hm.fixed_point) {
    log << fmt::format(
        "{}: remainder fixed point after {} iteration(s): the tube with the {} disturbance pieces stays strictly "
        "inside the regions they were computed on, over [0, {:.4g}] s; largest |w| = {:.4g}.",
        mode.name, hm.iterations, P, hm.verified_until, wmax);
  } else {
    log << fmt::format("{}: NO remainder fixed point after {} iteration(s): the disturbance bound is not proven.",
                       mode.name, hm.iterations);
  }
  hm.report = log.str();
  return hm;
}

std::vector<HelicopterMode> build_modes(const Design& design, const RemainderOptions& options,
                                        const PaperSets& sets, const Parameters& params) {
  std::vector<HelicopterMode> out(kAllModes.size());
  tbb::parallel_for(std::size_t{0}, kAllModes.size(),
                    [&](std::size_t i) { out[i] = build_mode(kAllModes[i], design, options, sets, params); });
  return out;
}

}  // namespace switchyard::helicopter
