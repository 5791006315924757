// Assumption 1 (prove_invariance) against closed forms and against simulation.
#include <doctest/doctest.h>

#include "helpers.hpp"
#include "paper_modes.hpp"

#include <random>

using namespace reach_test;

namespace {

// x' = -a (x - r) + w, |w| <= wbar, S(r) = r + (-eps, eps), X = (xlo, xhi), R = [rl, rh].
SetpointMode disturbed_scalar(double a, double wbar, double eps, double xlo, double xhi, double rl, double rh) {
  SetpointMode m = scalar_mode("scalar", a, Box(vec({rl}), vec({rh})), eps, true, 0, 0, Boundary::Open, xlo, xhi);
  m.dynamics.B = Eigen::MatrixXd::Identity(1, 1);
  m.dynamics.disturbance = {DisturbancePiece{std::numeric_limits<double>::infinity(), Zonotope(vec({0.0}), Eigen::MatrixXd::Constant(1, 1, wbar))}};
  return m;
}

// Closed form: with eps > wbar / a every state stays within eps of r (|e| shrinks while
// |e| > wbar / a), and the states of S(r) come within eps of r - eps and r + eps: Assumption 1
// holds exactly for r in [xlo + eps, xhi - eps].
struct Truth {
  double lo, hi;
};
Truth truth(double eps, double xlo, double xhi) { return {xlo + eps, xhi - eps}; }

TubeOptions tube_options() {
  TubeOptions o;
  o.step = 0.02;
  o.horizon = 30.0;
  return o;
}

}  // namespace

TEST_CASE("invariance: the closed-form scalar mode, proven where it holds and only there") {
  // R inside the true set: proven on all of R.
  {
    const SetpointMode m = disturbed_scalar(1.0, 0.1, 0.5, -2.0, 2.0, -1.0, 1.0);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, tube_options()));
    CHECK(r.verdict == InvarianceVerdict::Proven);
    REQUIRE(r.references);
    CHECK(r.references->lower()(0) == -1.0);
    CHECK(r.references->upper()(0) == 1.0);
  }
  // R wider than the true set [-1.5, 1.5]: proven on a part, which lies inside the truth.
  {
    const SetpointMode m = disturbed_scalar(1.0, 0.1, 0.5, -2.0, 2.0, -3.0, 3.0);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, tube_options()));
    CAPTURE(r.reason);
    CHECK(r.verdict == InvarianceVerdict::ProvenOnPart);
    REQUIRE(r.references);
    CHECK(r.references->lower()(0) >= -1.5);
    CHECK(r.references->upper()(0) <= 1.5);
    CHECK(r.references->upper()(0) - r.references->lower()(0) > 0.9 * 3.0);  // most of it
  }
  // The disturbance's limit set wbar / a = 0.8 is wider than S (eps = 0.5): the tube never
  // returns into S, so the restart argument cannot prove it (the truth here: it fails for
  // r near the ends of X, holds in the middle; unknown is the sound answer).
  {
    const SetpointMode m = disturbed_scalar(1.0, 0.8, 0.5, -5.0, 5.0, -1.0, 1.0);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, tube_options()));
    CHECK(r.verdict == InvarianceVerdict::Unknown);
    CHECK(r.reason.find("S_i") != std::string::npos);
  }
  // S leaves X already at t = 0 for every r: unknown, naming X_i.
  {
    const SetpointMode m = disturbed_scalar(1.0, 0.1, 3.0, -2.0, 2.0, -0.1, 0.1);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, tube_options()));
    CHECK(r.verdict == InvarianceVerdict::Unknown);
    CHECK(r.reason.find("X_i") != std::string::npos);
  }
}

// A 4-D ball of radius rho around the setpoint r·(1,1,1,1)/2 under e' = -e (Φ(t) = e^{-t} I),
// and X = {x : a·x < c} with the unit normal a = (1,1,1,1)/2. Closed form: a·x(t) = a·x* + e^{-t}
// a·e(0), largest at t = 0 with the value r + rho, so Assumption 1 holds exactly for r < c - rho.
// The box cover of the ball reaches r + 2 rho along a (√4 = 2): c between the two is what the
// exact support of the ball decides.
SetpointMode ball4(double rho, double c, double rl, double rh) {
  const Eigen::Index n = 4;
  SetpointMode m{.name = "ball4",
                 .state_names = {"x1", "x2", "x3", "x4"},
                 .references = Box(vec({rl}), vec({rh})),
                 .equilibrium_offset = Eigen::VectorXd::Zero(n),
                 .equilibrium_map = Eigen::MatrixXd::Constant(n, 1, 0.5),
                 .tracked = {0, 1, 2, 3},
                 .dynamics = {-Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Zero(n, 1), {}},
                 .initial_base = ProductSet(n),
                 .initial_shift = Eigen::MatrixXd::Constant(n, 1, 0.5),
                 .constraints = ProductSet(n)};
  m.initial_base.add({0, 1, 2, 3}, Ball(Eigen::VectorXd::Zero(n), rho, Boundary::Closed));
  m.constraints.add({0, 1, 2, 3}, HPolytope(Eigen::MatrixXd::Constant(1, n, 0.5), vec({c}), Boundary::Open));
  return m;
}

TEST_CASE("invariance: a 4-D ball against a diagonal face, exact where the box cover is not") {
  TubeOptions o = tube_options();
  // c = 1.5, rho = 1: true for r < 0.5; the box cover would need r < -0.5.
  {
    const SetpointMode m = ball4(1.0, 1.5, -1.0, 0.4);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, o));
    CAPTURE(r.reason);
    CHECK(r.verdict == InvarianceVerdict::Proven);
  }
  // R = [-1, 1] reaches past the truth: proven on a part inside r < 0.5, most of [-1, 0.5).
  {
    const SetpointMode m = ball4(1.0, 1.5, -1.0, 1.0);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, o));
    CAPTURE(r.reason);
    CHECK(r.verdict == InvarianceVerdict::ProvenOnPart);
    REQUIRE(r.references);
    CHECK(r.references->upper()(0) < 0.5);
    CHECK(r.references->upper()(0) > 0.45);
    CHECK(r.references->lower()(0) == -1.0);
  }
  // A face the ball itself crosses at t = 0 (c = 0.9 < rho): never proven.
  {
    const SetpointMode m = ball4(1.0, 0.9, 0.0, 0.0);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, o));
    CHECK(r.verdict == InvarianceVerdict::Unknown);
    CHECK(r.reason.find("X_i") != std::string::npos);
  }
}

TEST_CASE("invariance: random scalar modes, never proven outside the closed-form truth") {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int proven = 0, holds_with_margin = 0, found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double a = 0.3 + 2.0 * U(rng), eps = 0.2 + U(rng), wbar = a * eps * 1.2 * U(rng);
    const double xlo = -1.0 - 3.0 * U(rng), xhi = 1.0 + 3.0 * U(rng);
    const double rl = xlo + 4.0 * U(rng) - 1.0, rh = rl + 0.1 + 2.0 * U(rng);
    CAPTURE(trial);
    const SetpointMode m = disturbed_scalar(a, wbar, eps, xlo, xhi, rl, rh);
    const InvarianceResult r = prove_invariance(m, mode_tube(m, tube_options()));
    const Truth t = truth(eps, xlo, xhi);
    const bool bound_true = wbar < a * eps;  // the closed form above applies
    if (r.verdict != InvarianceVerdict::Unknown) {
      ++proven;
      REQUIRE(r.references);
      if (bound_true) {
        CHECK(r.references->lower()(0) >= t.lo);
        CHECK(r.references->upper()(0) <= t.hi);
      } else {
        // wbar >= a eps: the tube cannot return into S; a proof here would be wrong-headed.
        FAIL_CHECK("proven although the limit set is not inside S");
      }
    }
    if (bound_true && wbar < 0.9 * a * eps && rl > t.lo + 0.05 && rh < t.hi - 0.05) {
      ++holds_with_margin;
      if (r.verdict == InvarianceVerdict::Proven) ++found;
    }
  }
  MESSAGE("proven " << proven << " of 60; proven on all of R in " << found << " of the " << holds_with_margin
                    << " cases where it holds on R with a margin");
  CHECK(found == holds_with_margin);
}

TEST_CASE("invariance: the paper's modes, checked by simulation where proven") {
  const std::vector<SetpointMode> modes{hover(), cruise(), ascend(), descend()};
  std::mt19937_64 rng(7);
  for (const SetpointMode& m : modes) {
    CAPTURE(m.name);
    TubeOptions o;
    o.step = 0.05;
    o.horizon = 60.0;
    const InvarianceResult r = prove_invariance(m, mode_tube(m, o));
    MESSAGE(m.name << ": " << std::string(to_string(r.verdict)) << " - " << r.reason);
    if (r.verdict == InvarianceVerdict::Unknown) continue;
    REQUIRE(r.references);
    // Random references in the proven box, random starts in S_i(r), random piecewise-constant
    // disturbances at the corners of W: no run leaves X_i over three restart times.
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int run = 0; run < 40; ++run) {
      Eigen::VectorXd ref(m.reference_dim());
      for (Eigen::Index j = 0; j < ref.size(); ++j) {
        const double lo = std::max(r.references->lower()(j), -20.0), hi = std::min(r.references->upper()(j), 20.0);
        ref(j) = lo + (hi - lo) * U(rng);
      }
      const Eigen::VectorXd x0 = sample_initial(m, ref, rng);
      const auto& pieces = m.dynamics.disturbance;
      std::vector<Eigen::VectorXd> corners;
      for (int c = 0; c < 64; ++c) {
        const double t = 0.5 * c;
        std::size_t p = 0;
        while (p + 1 < pieces.size() && t >= pieces[p].until) ++p;
        Eigen::VectorXd w = pieces.empty() ? Eigen::VectorXd() : pieces[p].set.center();
        for (Eigen::Index g = 0; !pieces.empty() && g < pieces[p].set.num_generators(); ++g)
          w += (U(rng) < 0.5 ? -1.0 : 1.0) * pieces[p].set.generators().col(g);
        corners.push_back(w);
      }
      Stage s;
      s.mode = m.name;
      s.timed_field = error_dynamics_field(m.dynamics.A, m.dynamics.B, m.tracked, m.equilibrium(ref),
                                       [corners](double t) { return corners[std::min<std::size_t>(63, static_cast<std::size_t>(t / 0.5))]; });
      s.constraint = [&m](const Eigen::VectorXd& x) { return contains(m.constraints, x).holds(); };
      s.max_duration = 3.0 * r.restart_time;
      SimulationOptions so;
      so.record = false;
      so.max_step = 0.05;
      so.output_step = 0.05;
      const SimulationResult res = simulate({s}, x0, so);
      CHECK_MESSAGE(!res.violation, res.message);
    }
  }
}
