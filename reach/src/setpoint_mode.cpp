#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/reach/hurwitz.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "internal.hpp"

namespace switchyard::reach {
namespace detail {

std::vector<Eigen::Index> tracked_position(const SetpointMode& mode) {
  std::vector<Eigen::Index> pos(static_cast<std::size_t>(std::max<Eigen::Index>(mode.state_dim(), 0)), -1);
  for (std::size_t a = 0; a < mode.tracked.size(); ++a) {
    const Eigen::Index c = mode.tracked[a];
    if (c >= 0 && c < mode.state_dim()) pos[static_cast<std::size_t>(c)] = static_cast<Eigen::Index>(a);
  }
  return pos;
}

bool block_bounds(const ProductSet::Block& block, Eigen::Index local) {
  return std::visit(
      [local](const auto& s) -> bool {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return std::isfinite(s.lower()(local)) || std::isfinite(s.upper()(local));
        } else if constexpr (std::is_same_v<T, HPolytope>) {
          for (Eigen::Index q = 0; q < s.num_constraints(); ++q)
            if (s.A()(q, local) != 0.0 && std::isfinite(s.b()(q))) return true;
          return false;
        } else {
          return true;  // Ball, Zonotope
        }
      },
      block);
}

std::string coord_name(const SetpointMode& mode, Eigen::Index c) {
  if (c >= 0 && static_cast<std::size_t>(c) < mode.state_names.size() && !mode.state_names[static_cast<std::size_t>(c)].empty())
    return fmt::format("{} (x[{}])", mode.state_names[static_cast<std::size_t>(c)], c);
  return fmt::format("x[{}]", c);
}

TargetRows target_rows(const SetpointMode& from, const ProductSet& set, const Eigen::MatrixXd& shift,
                       const std::string& set_name, bool balls_may_be_time_only, int polygon_facets) {
  TargetRows out;
  const Eigen::Index k = static_cast<Eigen::Index>(from.tracked.size());
  const Eigen::Index m = shift.cols();
  const auto tp = tracked_position(from);
  auto shift_row = [&](Eigen::Index c) -> Eigen::VectorXd {
    if (m == 0) return Eigen::VectorXd();
    return shift.row(c).transpose();
  };
  auto zero_ar = [&]() { return Eigen::VectorXd::Zero(m).eval(); };
  for (const auto& entry : set.blocks()) {
    const auto& C = entry.coords;
    const auto d = static_cast<Eigen::Index>(C.size());
    // Structural: a bounded coordinate the from mode does not track.
    for (Eigen::Index l = 0; l < d; ++l) {
      const Eigen::Index c = C[static_cast<std::size_t>(l)];
      if (tp[static_cast<std::size_t>(c)] < 0 && block_bounds(entry.set, l) && !out.structural_fail) {
        out.structural_fail = true;
        out.structural_reason = fmt::format(
            "{} bounds {}, which mode '{}' leaves free: S_{} and the flow of '{}' are invariant under translation "
            "along it, so no bounded target in it is reached from all of S_{}",
            set_name, coord_name(from, c), from.name, from.name, from.name, from.name);
      }
    }
    if (out.structural_fail) continue;
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) {
            const bool strict = s.boundary() == Boundary::Open;
            for (Eigen::Index l = 0; l < d; ++l) {
              const Eigen::Index c = C[static_cast<std::size_t>(l)];
              const Eigen::Index p = tp[static_cast<std::size_t>(c)];
              if (p < 0) continue;
              Eigen::VectorXd sr = m > 0 ? shift_row(c) : Eigen::VectorXd();
              if (std::isfinite(s.upper()(l))) {
                Row r{Eigen::VectorXd::Zero(k), m > 0 ? (-sr).eval() : zero_ar(), s.upper()(l), strict};
                r.a(p) = 1.0;
                out.inner.push_back(r);
                out.outer.push_back(r);
              }
              if (std::isfinite(s.lower()(l))) {
                Row r{Eigen::VectorXd::Zero(k), m > 0 ? sr : zero_ar(), -s.lower()(l), strict};
                r.a(p) = -1.0;
                out.inner.push_back(r);
                out.outer.push_back(r);
              }
            }
          } else if constexpr (std::is_same_v<T, HPolytope>) {
            const bool strict = s.boundary() == Boundary::Open;
            for (Eigen::Index q = 0; q < s.num_constraints(); ++q) {
              if (!std::isfinite(s.b()(q))) continue;
              Row r{Eigen::VectorXd::Zero(k), zero_ar(), s.b()(q), strict};
              for (Eigen::Index l = 0; l < d; ++l) {
                const double coef = s.A()(q, l);
                if (coef == 0.0) continue;
                const Eigen::Index c = C[static_cast<std::size_t>(l)];
                r.a(tp[static_cast<std::size_t>(c)]) += coef;
                if (m > 0) r.ar -= coef * shift_row(c);
              }
              out.inner.push_back(r);
              out.outer.push_back(r);
            }
          } else if constexpr (std::is_same_v<T, Ball>) {
            const bool strict = s.boundary() == Boundary::Open;
            bool moving = false;
            if (m > 0)
              for (Eigen::Index l = 0; l < d; ++l)
                if (shift.row(C[static_cast<std::size_t>(l)]).cwiseAbs().maxCoeff() != 0.0) moving = true;
            std::vector<Eigen::Index> pos;
            for (auto c : C) pos.push_back(tp[static_cast<std::size_t>(c)]);
            const double rho = s.radius();
            // Normals: 2-D regular polygons, otherwise the coordinate axes.
            std::vector<Eigen::VectorXd> normals;
            if (d == 2) {
              const int N = std::max(polygon_facets, 4);
              for (int q = 0; q < N; ++q) {
                const double th = 2.0 * std::numbers::pi * q / N;
                Eigen::VectorXd nv(2);
                nv << std::cos(th), std::sin(th);
                normals.push_back(nv);
              }
            } else {
              for (Eigen::Index l = 0; l < d; ++l) {
                Eigen::VectorXd nv = Eigen::VectorXd::Zero(d);
                nv(l) = 1.0;
                normals.push_back(nv);
                nv(l) = -1.0;
                normals.push_back(nv);
              }
            }
            const double inner_b = d == 2 ? rho * std::cos(std::numbers::pi / std::max(polygon_facets, 4)) * (1.0 - 1e-9)
                                          : rho / std::sqrt(static_cast<double>(d)) * (1.0 - 1e-9);
            const double outer_b = rho * (1.0 + 1e-9);
            auto make_row = [&](const Eigen::VectorXd& nv, double radius_term) {
              Row r{Eigen::VectorXd::Zero(k), zero_ar(), radius_term + nv.dot(s.center()), false};
              for (Eigen::Index l = 0; l < d; ++l) {
                r.a(pos[static_cast<std::size_t>(l)]) += nv(l);
                if (m > 0) r.ar -= nv(l) * shift_row(C[static_cast<std::size_t>(l)]);
              }
              return r;
            };
            if (!moving && balls_may_be_time_only) {
              out.balls.push_back(BallBlock{pos, s.center(), rho, strict});
            } else {
              for (const auto& nv : normals) out.inner.push_back(make_row(nv, inner_b));
            }
            for (const auto& nv : normals) out.outer.push_back(make_row(nv, outer_b));
          } else {
            out.unsupported = true;
            out.unsupported_reason = fmt::format("{}: zonotope blocks are not supported as targets", set_name);
          }
        },
        entry.set);
  }
  return out;
}

}  // namespace detail

namespace {
[[noreturn]] void fail(const SetpointMode& mode, const std::string& what) {
  throw std::invalid_argument(fmt::format("mode '{}': {}", mode.name, what));
}

bool block_empty(const ProductSet::Block& b) {
  return std::visit(
      [](const auto& s) -> bool {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return s.boundary() == Boundary::Open && ((s.upper() - s.lower()).array() <= 0.0).any();
        } else if constexpr (std::is_same_v<T, Ball>) {
          return s.boundary() == Boundary::Open && s.radius() <= 0.0;
        } else {
          return false;
        }
      },
      b);
}
}  // namespace

void validate(const SetpointMode& mode) {
  const Eigen::Index n = mode.state_dim();
  const Eigen::Index m = mode.reference_dim();
  if (n < 1) fail(mode, "equilibrium_offset must have the state dimension n >= 1");
  if (!mode.state_names.empty() && static_cast<Eigen::Index>(mode.state_names.size()) != n)
    fail(mode, fmt::format("state_names has {} names, expected n = {}", mode.state_names.size(), n));
  if (!mode.equilibrium_offset.allFinite()) fail(mode, "equilibrium_offset has NaN or infinite entries");
  if (mode.equilibrium_map.rows() != n || mode.equilibrium_map.cols() != m)
    fail(mode, fmt::format("equilibrium_map must be n x m = {}x{}, got {}x{}", n, m, mode.equilibrium_map.rows(),
                           mode.equilibrium_map.cols()));
  if (!mode.equilibrium_map.allFinite()) fail(mode, "equilibrium_map has NaN or infinite entries");
  if (mode.initial_shift.rows() != n || mode.initial_shift.cols() != m)
    fail(mode, fmt::format("initial_shift must be n x m = {}x{}, got {}x{}", n, m, mode.initial_shift.rows(),
                           mode.initial_shift.cols()));
  if (!mode.initial_shift.allFinite()) fail(mode, "initial_shift has NaN or infinite entries");
  if (mode.tracked.empty()) fail(mode, "tracked must list at least one coordinate");
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  for (auto c : mode.tracked) {
    if (c < 0 || c >= n) fail(mode, fmt::format("tracked coordinate {} is outside [0, {})", c, n));
    if (seen[static_cast<std::size_t>(c)]) fail(mode, fmt::format("tracked coordinate {} is listed twice", c));
    seen[static_cast<std::size_t>(c)] = true;
  }
  const auto k = static_cast<Eigen::Index>(mode.tracked.size());
  const auto& A = mode.dynamics.A;
  if (A.rows() != k || A.cols() != k)
    fail(mode, fmt::format("dynamics.A must be k x k = {0}x{0} (k = tracked coordinates), got {1}x{2}", k, A.rows(),
                           A.cols()));
  if (!A.allFinite()) fail(mode, "dynamics.A has NaN or infinite entries");
  if (const HurwitzProof hp = prove_hurwitz(A); !hp.proven())
    fail(mode, fmt::format("dynamics.A: expected a Hurwitz matrix; {}", hurwitz_failure_message(hp)));
  const auto& B = mode.dynamics.B;
  if (B.rows() != k && !(B.size() == 0 && mode.dynamics.disturbance.empty()))
    fail(mode, fmt::format("dynamics.B must have k = {} rows, got {}", k, B.rows()));
  if (!B.allFinite()) fail(mode, "dynamics.B has NaN or infinite entries");
  double prev = -detail::kInf;
  for (std::size_t q = 0; q < mode.dynamics.disturbance.size(); ++q) {
    const auto& piece = mode.dynamics.disturbance[q];
    if (piece.set.dim() != B.cols())
      fail(mode, fmt::format("disturbance piece {} has dimension {}, expected p = B.cols() = {}", q, piece.set.dim(),
                             B.cols()));
    if (std::isnan(piece.until) || !(piece.until > prev))
      fail(mode, fmt::format("disturbance pieces must have strictly increasing 'until' (piece {})", q));
    prev = piece.until;
  }
  if (!mode.dynamics.disturbance.empty() && std::isfinite(prev))
    fail(mode, "the last disturbance piece must have until = +infinity");
  if (mode.initial_base.dim() != n)
    fail(mode, fmt::format("initial_base has dimension {}, expected n = {}", mode.initial_base.dim(), n));
  if (mode.constraints.dim() != n)
    fail(mode, fmt::format("constraints has dimension {}, expected n = {}", mode.constraints.dim(), n));
  // Free coordinates stay unbounded in S_i and X_i; tracked ones are bounded in S_i.
  std::vector<bool> bounded(static_cast<std::size_t>(n), false);
  for (const auto& e : mode.initial_base.blocks()) {
    if (block_empty(e.set)) fail(mode, "initial_base has an empty block (an open set of zero width)");
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index c = e.coords[l];
      const bool b = detail::block_bounds(e.set, static_cast<Eigen::Index>(l));
      if (b && !seen[static_cast<std::size_t>(c)])
        fail(mode, fmt::format("the initial set bounds {}, which is free (not tracked)", detail::coord_name(mode, c)));
      if (b) bounded[static_cast<std::size_t>(c)] = true;
    }
  }
  for (auto c : mode.tracked)
    if (!bounded[static_cast<std::size_t>(c)])
      fail(mode, fmt::format("the initial set must be bounded on tracked coordinate {}", detail::coord_name(mode, c)));
  for (const auto& e : mode.constraints.blocks()) {
    if (block_empty(e.set)) fail(mode, "constraints has an empty block (an open set of zero width)");
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index c = e.coords[l];
      if (detail::block_bounds(e.set, static_cast<Eigen::Index>(l)) && !seen[static_cast<std::size_t>(c)])
        fail(mode, fmt::format("the constraints bound {}, which is free (not tracked)", detail::coord_name(mode, c)));
    }
    const bool ok = std::holds_alternative<Box>(e.set) || std::holds_alternative<HPolytope>(e.set);
    if (!ok) fail(mode, "constraint blocks must be Box or HPolytope");
  }
  detail::check_magnitudes(mode);
}

}  // namespace switchyard::reach
