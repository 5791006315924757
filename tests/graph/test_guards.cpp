// The guard writer and the supervisor against an independent oracle: exact rational membership
// (Boost.Multiprecision cpp_rational) in the original sets S_i(r) = base ⊕ {G r} and X_i, on
// states sampled around random sets and on and beside the guards' boundaries. A guard that says
// inside must be inside exactly; "outside" of an exactly described set must be outside exactly.

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <variant>

#include <boost/multiprecision/cpp_int.hpp>

#include <switchyard/graph.hpp>
#include <switchyard/graph/guard_export.hpp>
#include <switchyard/sets/containment.hpp>
#include <switchyard/supervisor/guard_file.hpp>
#include <switchyard/supervisor/supervisor.hpp>

using namespace switchyard;
using namespace switchyard::graph;
namespace sv = switchyard::supervisor;
using Q = boost::multiprecision::cpp_rational;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;

bool exact_member(const ProductSet& set, const Eigen::VectorXd& x, const Eigen::MatrixXd* shift, const Eigen::VectorXd& r) {
  const auto n = x.size();
  std::vector<Q> y(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    Q v(x(i));
    if (shift)
      for (Eigen::Index j = 0; j < r.size(); ++j) v -= Q((*shift)(i, j)) * Q(r(j));
    y[static_cast<std::size_t>(i)] = v;
  }
  for (const auto& e : set.blocks()) {
    std::vector<Q> z;
    for (auto c : e.coords) z.push_back(y[static_cast<std::size_t>(c)]);
    const std::size_t d = z.size();
    const bool in = std::visit(
        [&](const auto& s) -> bool {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) {
            const bool open = s.boundary() == Boundary::Open;
            for (std::size_t k = 0; k < d; ++k) {
              const auto ki = static_cast<Eigen::Index>(k);
              if (std::isfinite(s.lower()(ki)) && (open ? !(z[k] > Q(s.lower()(ki))) : !(z[k] >= Q(s.lower()(ki))))) return false;
              if (std::isfinite(s.upper()(ki)) && (open ? !(z[k] < Q(s.upper()(ki))) : !(z[k] <= Q(s.upper()(ki))))) return false;
            }
            return true;
          } else if constexpr (std::is_same_v<T, Ball>) {
            Q sum(0);
            for (std::size_t k = 0; k < d; ++k) {
              const Q dz = z[k] - Q(s.center()(static_cast<Eigen::Index>(k)));
              sum += dz * dz;
            }
            const Q rho2 = Q(s.radius()) * Q(s.radius());
            return s.boundary() == Boundary::Open ? sum < rho2 : sum <= rho2;
          } else if constexpr (std::is_same_v<T, HPolytope>) {
            for (Eigen::Index k = 0; k < s.A().rows(); ++k) {
              Q lhs(0);
              for (std::size_t i = 0; i < d; ++i) lhs += Q(s.A()(k, static_cast<Eigen::Index>(i))) * z[i];
              if (s.boundary() == Boundary::Open ? !(lhs < Q(s.b()(k))) : !(lhs <= Q(s.b()(k)))) return false;
            }
            return true;
          } else {
            // A full-dimensional 2-D zonotope: |ν·(z − c)| ≤ Σ_l |ν·g_l| for every generator's normal.
            const Eigen::MatrixXd& G = s.generators();
            REQUIRE(d == 2);
            for (Eigen::Index k = 0; k < G.cols(); ++k) {
              const Q n0 = -Q(G(1, k)), n1 = Q(G(0, k));
              Q lhs = n0 * (z[0] - Q(s.center()(0))) + n1 * (z[1] - Q(s.center()(1)));
              if (lhs < 0) lhs = -lhs;
              Q support(0);
              for (Eigen::Index l = 0; l < G.cols(); ++l) {
                Q t = n0 * Q(G(0, l)) + n1 * Q(G(1, l));
                support += t < 0 ? Q(-t) : t;
              }
              if (lhs > support) return false;
            }
            return true;
          }
        },
        e.set);
    if (!in) return false;
  }
  return true;
}

/// A mode over R^4 with a 2-D reference whose sets are random: block {0,1} a box, ball,
/// zonotope (general or axis-aligned) or H-polytope; block {2,3} a ball or a box, or one 4-D
/// ball; a shift G with 0/1 and arbitrary entries; X_i a box and an H-polytope.
/// A mode over R^4 with only what the guard writer reads (sets, shift, references) filled in.
reach::SetpointMode blank_mode(std::string name, Box references) {
  const auto m = references.dim();
  return reach::SetpointMode{.name = std::move(name), .state_names = {}, .references = std::move(references),
                             .equilibrium_offset = Eigen::VectorXd::Zero(4), .equilibrium_map = Eigen::MatrixXd::Zero(4, m),
                             .tracked = {}, .dynamics = {}, .initial_base = ProductSet(4),
                             .initial_shift = Eigen::MatrixXd::Zero(4, m), .constraints = ProductSet(4)};
}

reach::SetpointMode random_mode(std::mt19937_64& rng, int id) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 4);
  std::string name = "m";
  name += std::to_string(id);  // (GCC 12 warns falsely of overlapping memcpy for "m" + to_string)
  reach::SetpointMode m = blank_mode(std::move(name), Box(Eigen::Vector2d(-2, -1), Eigen::Vector2d(2, 3)));
  const int shift_kind = std::uniform_int_distribution<int>(0, 2)(rng);
  for (Eigen::Index i = 0; i < 4; ++i)
    for (Eigen::Index j = 0; j < 2; ++j) {
      if (shift_kind == 1 && i == j) m.initial_shift(i, j) = 1.0;
      if (shift_kind == 2) m.initial_shift(i, j) = u(rng) * 0.7;
    }
  m.equilibrium_map = m.initial_shift;
  m.initial_base = ProductSet(4);
  const Boundary bd = pick(rng) % 2 ? Boundary::Open : Boundary::Closed;
  const Eigen::Vector2d c(u(rng), u(rng));
  if (std::uniform_int_distribution<int>(0, 5)(rng) == 0) {
    m.initial_base.add({0, 1, 2, 3}, Ball(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)), 0.5 + std::fabs(u(rng)), bd));
  } else {
    switch (pick(rng)) {
      case 0: m.initial_base.add({0, 1}, Box(c - Eigen::Vector2d(0.3, 0.7), c + Eigen::Vector2d(0.9, 0.1), bd)); break;
      case 1: m.initial_base.add({0, 1}, Ball(c, 0.1 + std::fabs(u(rng)), bd)); break;
      case 2: {
        Eigen::MatrixXd G(2, 3);
        for (Eigen::Index k = 0; k < 6; ++k) G(k % 2, k / 2) = u(rng);
        m.initial_base.add({0, 1}, Zonotope(c, G));
        break;
      }
      case 3: m.initial_base.add({0, 1}, Zonotope(c, Eigen::MatrixXd(Eigen::Vector2d(u(rng), u(rng)).asDiagonal()))); break;
      default: {
        Eigen::MatrixXd A(5, 2);
        Eigen::VectorXd b(5);
        for (Eigen::Index k = 0; k < 5; ++k) {
          const double t = 2 * M_PI * static_cast<double>(k) / 5 + 0.3 * u(rng);
          A(k, 0) = std::cos(t);
          A(k, 1) = std::sin(t);
          b(k) = A.row(k).dot(c) + 0.5;
        }
        m.initial_base.add({0, 1}, HPolytope(A, b, bd));
      }
    }
    if (pick(rng) % 2)
      m.initial_base.add({2, 3}, Ball(Eigen::Vector2d(u(rng), u(rng)), 0.2 + std::fabs(u(rng)), bd));
    else
      m.initial_base.add({3}, Box(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5), bd));
  }
  m.constraints = ProductSet(4);
  m.constraints.add({0, 1}, Box(Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, 4), bd));
  Eigen::MatrixXd A(1, 2);
  A << 1.0, u(rng);
  m.constraints.add({2, 3}, HPolytope(A, Eigen::VectorXd::Constant(1, 2.5), bd == Boundary::Open ? Boundary::Closed : Boundary::Open));
  return m;
}

struct Tally {
  long inside = 0, outside = 0, undecided = 0;
};

void check_modes(int instances, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tally init, cons;
  for (int inst = 0; inst < instances; ++inst) {
    std::vector<reach::SetpointMode> modes{random_mode(rng, inst)};
    const sv::Supervisor sup(guard_table(modes));
    const reach::SetpointMode& m = modes[0];
    const sv::GuardMode& gm = sup.table().modes[0];
    for (int s = 0; s < samples; ++s) {
      Eigen::VectorXd r(2);
      r << 2 * u(rng), 1 + 2 * u(rng);
      const bool for_constraints = s % 3 == 2;
      const Eigen::VectorXd x =
          sample_near_region(m, r, sup.table(), for_constraints ? gm.constraints : gm.initial, for_constraints ? 4.0 : 1.6, rng);
      const std::span<const double> xs(x.data(), 4), rs(r.data(), 2);
      if (!for_constraints) {
        const sv::Membership v = sup.initial_membership(0, rs, xs);
        const bool truth = exact_member(m.initial_base, x, &m.initial_shift, r);
        CAPTURE(inst);
        CAPTURE(x.transpose());
        CAPTURE(r.transpose());
        if (v == sv::Membership::Inside) CHECK(truth);
        if (v == sv::Membership::Outside) {
          CHECK(sup.table().regions[gm.initial].exact == 1);
          CHECK_FALSE(truth);
        }
        (v == sv::Membership::Inside ? init.inside : v == sv::Membership::Outside ? init.outside : init.undecided)++;
      } else {
        const sv::Membership v = sup.constraint_membership(0, xs);
        const bool truth = exact_member(m.constraints, x, nullptr, r);
        CAPTURE(x.transpose());
        if (v == sv::Membership::Inside) CHECK(truth);
        if (v == sv::Membership::Outside) CHECK_FALSE(truth);
        (v == sv::Membership::Inside ? cons.inside : v == sv::Membership::Outside ? cons.outside : cons.undecided)++;
      }
    }
    // The inner approximations are not empty: the centre of every block (y = c) is inside.
    Eigen::VectorXd r(2);
    r << 0.5, 0.5;
    if (sup.table().regions[gm.initial].available && !std::holds_alternative<HPolytope>(m.initial_base.blocks()[0].set)) {
      const Eigen::VectorXd centre = sample_initial_state(m, r, nullptr);
      CHECK(sup.initial_membership(0, {r.data(), 2}, {centre.data(), 4}) == sv::Membership::Inside);
    }
  }
  // Every verdict occurs (the sampler reaches both sides and the boundaries).
  CHECK(init.inside > 0);
  CHECK(init.undecided > 0);
  CHECK(cons.inside > 0);
  CHECK(cons.outside > 0);
  CHECK(cons.undecided > 0);
  MESSAGE("initial: " << init.inside << " inside, " << init.outside << " outside, " << init.undecided
                      << " undecided; constraints: " << cons.inside << " / " << cons.outside << " / " << cons.undecided);
}

}  // namespace

TEST_CASE("guards: supervisor verdicts agree with exact rational membership in the original sets") {
  check_modes(120, 150, 7);
}

TEST_CASE("guards: an inscribed ball polytope holds well inside the ball, a 3-D zonotope has no guard") {
  reach::SetpointMode m = blank_mode("b", Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)));
  m.initial_base.add({0, 1, 2, 3}, Ball(Eigen::Vector4d(0, 0, 48.02, 0), 0.2, Boundary::Open));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0, 1);
  const sv::Supervisor sup(guard_table({m}));
  const Eigen::VectorXd r = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector4d dir(nd(rng), nd(rng), nd(rng), nd(rng));
    // Inside the polytope's inscribed ball (radius h/√2 ≥ 0.65ρ in 4-D): must hold.
    const Eigen::VectorXd x = Eigen::Vector4d(0, 0, 48.02, 0) + 0.6 * 0.2 * dir.normalized();
    CHECK(sup.initial_membership(0, {r.data(), 1}, {x.data(), 4}) == sv::Membership::Inside);
  }
  reach::SetpointMode z = m;
  Eigen::MatrixXd G(3, 3);
  G << 1, 1, 0, 0, 1, 1, 1, 0, 1;
  z.initial_base = ProductSet(4);
  z.initial_base.add({0, 1, 2}, Zonotope(Eigen::Vector3d::Zero(), G));
  const sv::Supervisor sz(guard_table({z}));
  CHECK(sz.table().regions[sz.table().modes[0].initial].available == 0);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  CHECK(sz.initial_membership(0, {r.data(), 1}, {x0.data(), 4}) == sv::Membership::Undecided);
}

TEST_CASE("guards: the helicopter and three-modes tables agree with the sets' own containment test") {
  for (const char* file : {"apps/helicopter/helicopter.toml", "examples/three-modes.toml"}) {
    const ModeLibrary lib = load_library(source_dir / file);
    const sv::Supervisor sup(guard_table(lib.modes));
    // The file round trip gives the same table.
    const std::string text = sv::format_guard_file(sup.table());
    CHECK(sv::format_guard_file(sv::parse_guard_file(text)) == text);
    std::mt19937_64 rng(5);
    int inside = 0;
    for (std::uint32_t i = 0; i < lib.modes.size(); ++i) {
      const Eigen::VectorXd r = choose_reference(lib.modes[i].references);
      for (int s = 0; s < 400; ++s) {
        const Eigen::VectorXd x = sample_near_region(lib.modes[i], r, sup.table(), sup.table().modes[i].initial, 1.3, rng);
        const auto v = sup.initial_membership(i, {r.data(), static_cast<std::size_t>(r.size())}, {x.data(), static_cast<std::size_t>(x.size())});
        if (v == sv::Membership::Inside) {
          ++inside;
          CHECK(in_initial_set(lib.modes[i], r, x));
        }
        const auto c = sup.constraint_membership(i, {x.data(), static_cast<std::size_t>(x.size())});
        if (c == sv::Membership::Inside) CHECK(contains(lib.modes[i].constraints, x).verdict == Verdict::Contained);
        if (c == sv::Membership::Outside) CHECK(contains(lib.modes[i].constraints, x).verdict == Verdict::NotContained);
      }
    }
    CHECK(inside > 100);
  }
}

TEST_SUITE("long") {
  TEST_CASE("guards: exact-oracle agreement on 10^6 sampled states") { check_modes(2000, 500, 11); }
}
