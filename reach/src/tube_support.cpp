#include "tube_support.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "internal.hpp"

namespace switchyard::reach::detail {

namespace bn = boost::numeric;

ExactInitialSet exact_initial_set(const SetpointMode& mode, const ModeTube& tube) {
  const Eigen::Index k = tube.k;
  const auto tp = tracked_position(mode);
  ExactInitialSet out;
  out.shift.assign(static_cast<std::size_t>(k), Interval(0.0));
  for (Eigen::Index i = 0; i < k; ++i) {
    Interval s = -Interval(tube.offset(i));
    for (Eigen::Index j = 0; j < tube.m; ++j)
      if (tube.S(i, j) != 0.0) s += Interval(tube.S(i, j)) * Interval(tube.reference_origin(j));
    out.shift[static_cast<std::size_t>(i)] = s;
  }
  for (const auto& entry : mode.initial_base.blocks()) {
    std::vector<Eigen::Index> pos;
    for (Eigen::Index c : entry.coords) pos.push_back(tp[static_cast<std::size_t>(c)]);
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) {
            for (std::size_t l = 0; l < pos.size(); ++l) {
              if (pos[l] < 0) continue;
              const auto li = static_cast<Eigen::Index>(l);
              if (!std::isfinite(s.lower()(li)) || !std::isfinite(s.upper()(li)))
                throw std::invalid_argument(fmt::format("exact_initial_set: mode '{}': the initial set is unbounded on {}", mode.name,
                                                        coord_name(mode, entry.coords[l])));
              out.shift[static_cast<std::size_t>(pos[l])] += Interval(s.lower()(li), s.upper()(li));
            }
          } else if constexpr (std::is_same_v<T, Ball>) {
            out.balls.push_back({pos, s.center(), s.radius()});
          } else if constexpr (std::is_same_v<T, Zonotope>) {
            out.zonotopes.push_back({pos, s.center(), s.generators()});
          } else {
            throw std::invalid_argument(fmt::format("exact_initial_set: mode '{}': HPolytope blocks in the initial set are not supported",
                                                    mode.name));
          }
        },
        entry.set);
  }
  // Balls and zonotopes bound every coordinate they name, and S_i leaves free ones unbounded
  // (validate), so their positions are all tracked.
  for (const auto& b : out.balls)
    for (Eigen::Index p : b.pos)
      if (p < 0) throw std::invalid_argument(fmt::format("exact_initial_set: mode '{}': a ball of the initial set bounds a free coordinate", mode.name));
  for (const auto& z : out.zonotopes)
    for (Eigen::Index p : z.pos)
      if (p < 0) throw std::invalid_argument(fmt::format("exact_initial_set: mode '{}': a zonotope of the initial set bounds a free coordinate", mode.name));
  return out;
}

namespace {

// Everything below runs inside one RoundUpward guard (SupportTable's constructor): the cheap
// UpwardInterval instead of Interval, which switches the rounding mode per operation.
using UI = UpwardInterval;
using UIVec = std::vector<UI>;

// u = Pᵀ a with P ∈ mid ± rad (elementwise).
UIVec transposed_product(const Eigen::Ref<const Eigen::MatrixXd>& mid, const Eigen::Ref<const Eigen::MatrixXd>& rad,
                               const Eigen::VectorXd& a) {
  const Eigen::Index k = mid.rows();
  UIVec u(static_cast<std::size_t>(k), UI(0.0));
  for (Eigen::Index i = 0; i < k; ++i) {
    UI s(0.0);
    for (Eigen::Index l = 0; l < k; ++l) {
      if (a(l) == 0.0) continue;
      const double r = rad(l, i);
      const UI p = r == 0.0 ? UI(mid(l, i)) : UI(mid(l, i)) + UI(-r, r);
      s += p * UI(a(l));
    }
    u[static_cast<std::size_t>(i)] = s;
  }
  return u;
}

// An interval whose upper end bounds the support h_{Y0}(u) for every u in the interval vector,
// and w = Eᵀ a + Sᵀ u (the coefficients of r − r0).
UI support_of_start(const ModeTube& tube, const ExactInitialSet& y0, const Eigen::VectorXd& a, const UIVec& u,
                          UI* w) {
  UI h(0.0);
  for (std::size_t i = 0; i < u.size(); ++i) h += u[i] * UI(bn::lower(y0.shift[i]), bn::upper(y0.shift[i]));
  for (const auto& b : y0.balls) {
    // ‖u‖ ≤ sqrt(Σ max|u_l|²), rounded up: plain double arithmetic and std::sqrt under the
    // upward guard (not the interval sqrt, whose lower end switches the mode through fesetround
    // and would leave the x87 control word upward after the guard).
    double norm2 = 0.0;
    for (std::size_t l = 0; l < b.pos.size(); ++l) {
      const UI& ui = u[static_cast<std::size_t>(b.pos[l])];
      h += ui * UI(b.center(static_cast<Eigen::Index>(l)));
      const double mag = std::max(-bn::lower(ui), bn::upper(ui));
      norm2 += mag * mag;
    }
    opaque(norm2);
    double norm = std::sqrt(norm2);
    opaque(norm);
    h += UI(b.radius) * UI(-norm, norm);
  }
  for (const auto& z : y0.zonotopes) {
    for (std::size_t l = 0; l < z.pos.size(); ++l) h += u[static_cast<std::size_t>(z.pos[l])] * UI(z.center(static_cast<Eigen::Index>(l)));
    for (Eigen::Index j = 0; j < z.generators.cols(); ++j) {
      UI d(0.0);
      for (std::size_t l = 0; l < z.pos.size(); ++l)
        d += u[static_cast<std::size_t>(z.pos[l])] * UI(z.generators(static_cast<Eigen::Index>(l), j));
      h += bn::abs(d);
    }
  }
  for (Eigen::Index j = 0; j < tube.m; ++j) {
    UI wj(0.0);
    for (Eigen::Index i = 0; i < tube.k; ++i) {
      if (a(i) != 0.0 && tube.E(i, j) != 0.0) wj += UI(tube.E(i, j)) * UI(a(i));
      if (tube.S(i, j) != 0.0) wj += UI(tube.S(i, j)) * u[static_cast<std::size_t>(i)];
    }
    w[j] = wj;
  }
  return h;
}

// An upper bound of a · (co + V) over segment s (centre offset and disturbance part).
double support_of_rest(const ModeTube& tube, const Eigen::VectorXd& a, std::size_t sample) {
  UI rest(0.0);
  for (Eigen::Index i = 0; i < tube.k; ++i) {
    if (a(i) == 0.0) continue;
    const UI ai(a(i));
    const double co_err = tube.center_offset_err(i);
    rest += ai * (co_err == 0.0 ? UI(tube.center_offset(i)) : UI(tube.center_offset(i)) + UI(-co_err, co_err));
    rest += ai * UI(tube.v_center[sample](i));
    const double box = bn::upper(UI(sample == 0 ? 0.0 : tube.v_box[sample](i)) + UI(tube.v_seg_extra[sample](i)));
    if (box != 0.0) rest += ai * UI(-box, box);
  }
  return bn::upper(rest);
}

}  // namespace

SupportTable::SupportTable(const ModeTube& tube, const ExactInitialSet& y0, std::vector<Eigen::VectorXd> normals)
    : segments_(tube.size() > 0 ? tube.size() - 1 : 0), faces_(normals.size()), m_(tube.m), r0_(tube.reference_origin) {
  const auto m = static_cast<std::size_t>(m_);
  fixed_.resize(segments_ * faces_ * 2);
  w_.resize(segments_ * faces_ * 2 * m, Interval(0.0));
  std::vector<UI> w(m, UI(0.0));
  RoundUpward up;
  for (std::size_t s = 0; s < segments_; ++s) {
    const auto extra = tube.phi_seg_extra[s];
    for (std::size_t f = 0; f < faces_; ++f) {
      const Eigen::VectorXd& a = normals[f];
      const double rest = support_of_rest(tube, a, s);
      for (std::size_t e = 0; e < 2; ++e) {
        const std::size_t at = (s * faces_ + f) * 2 + e;
        const auto P = tube.phi(s + e);
        const UI h = support_of_start(tube, y0, a, transposed_product(P.mid, extra, a), w.data());
        fixed_[at] = bn::upper(UI(rest) + UI(bn::upper(h)));
        for (std::size_t j = 0; j < m; ++j) w_[at * m + j] = Interval(bn::lower(w[j]), bn::upper(w[j]));
      }
    }
  }
}

double SupportTable::upper(std::size_t segment, std::size_t face, const Box& refs) const {
  const double inf = std::numeric_limits<double>::infinity();
  const auto m = static_cast<std::size_t>(m_);
  double out = -inf;
  RoundUpward up;
  for (std::size_t e = 0; e < 2; ++e) {
    const std::size_t at = (segment * faces_ + face) * 2 + e;
    UpwardInterval h(fixed_[at]);
    for (std::size_t j = 0; j < m; ++j) {
      const UpwardInterval w(bn::lower(w_[at * m + j]), bn::upper(w_[at * m + j]));
      if (bn::lower(w) == 0.0 && bn::upper(w) == 0.0) continue;
      const auto ji = static_cast<Eigen::Index>(j);
      if (!std::isfinite(refs.lower()(ji)) || !std::isfinite(refs.upper()(ji))) return inf;
      h += w * (UpwardInterval(refs.lower()(ji), refs.upper()(ji)) - UpwardInterval(r0_(ji)));
    }
    out = std::max(out, bn::upper(h));
  }
  return out;
}

}  // namespace switchyard::reach::detail
