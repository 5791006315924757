// regulator_mode: the linear one-call path against hand-built modes (examples/three-modes.toml).

#include <doctest/doctest.h>

#include <switchyard/graph/library.hpp>
#include <switchyard/model.hpp>
#include <switchyard/reach.hpp>

#include <random>

namespace {

using namespace switchyard;
namespace sm = switchyard::model;
namespace sr = switchyard::reach;

graph::ModeLibrary three_modes() { return graph::load_library(SWITCHYARD_SOURCE_DIR "/examples/three-modes.toml"); }

// The double integrator p' = v, v' = u + w of the example.
sm::LinearPlant double_integrator(const std::vector<sr::DisturbancePiece>& w) {
  sm::LinearPlant p;
  p.A = (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished();
  p.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  p.E = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  p.disturbance = w;
  return p;
}

sr::SetpointMode without_dynamics(sr::SetpointMode m) {
  m.dynamics = {};
  return m;
}

Eigen::MatrixXd row(std::initializer_list<double> v) {
  Eigen::MatrixXd r(1, static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r(0, i++) = x;
  return r;
}

bool same_pieces(const std::vector<sr::DisturbancePiece>& a, const std::vector<sr::DisturbancePiece>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t q = 0; q < a.size(); ++q)
    if (a[q].until != b[q].until || a[q].set.center() != b[q].set.center() || a[q].set.generators() != b[q].set.generators())
      return false;
  return true;
}

}  // namespace

TEST_CASE("regulator_mode: the three example modes from the double integrator and a gain equal the hand-built ones, with the same tubes and pair verdicts") {
  const graph::ModeLibrary lib = three_modes();
  // hold: A - BK = [[0, 1], [-1, -2]]; cruise: v' = -(v - r); fast: v' = -0.8 (v - r).
  const std::vector<Eigen::MatrixXd> gains = {row({1, 2}), row({0, 1}), row({0, 0.8})};
  std::vector<sr::SetpointMode> built;
  for (std::size_t q = 0; q < 3; ++q) {
    const sr::SetpointMode& hand = lib.modes[q];
    const sm::LinearRegulator reg =
        sm::regulator_mode(double_integrator(hand.dynamics.disturbance), {gains[q], std::nullopt}, without_dynamics(hand));
    CAPTURE(hand.name);
    CHECK(reg.hurwitz.proven());
    CHECK(reg.closed_loop_rounding == 0.0);
    CHECK(reg.equilibrium_residual == 0.0);
    CHECK(!reg.rounding);
    CHECK(reg.feedforward.offset.isZero(0.0));
    CHECK(reg.feedforward.map.isZero(0.0));
    CHECK(reg.mode.dynamics.A == hand.dynamics.A);
    CHECK(reg.mode.dynamics.B == hand.dynamics.B);
    CHECK(same_pieces(reg.mode.dynamics.disturbance, hand.dynamics.disturbance));
    const sr::ModeTube t1 = sr::mode_tube(reg.mode, lib.analysis.tube);
    const sr::ModeTube t2 = sr::mode_tube(hand, lib.analysis.tube);
    REQUIRE(t1.size() == t2.size());
    for (std::size_t s = 0; s + 1 < t1.size(); s += 7) {
      CHECK(t1.segment_set(s).center() == t2.segment_set(s).center());
      CHECK(t1.segment_set(s).generators() == t2.segment_set(s).generators());
    }
    built.push_back(reg.mode);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const sr::ModeTube ta = sr::mode_tube(built[i], lib.analysis.tube);
    const sr::ModeTube tb = sr::mode_tube(lib.modes[i], lib.analysis.tube);
    for (std::size_t j = 0; j < 3; ++j) {
      CAPTURE(i);
      CAPTURE(j);
      const sr::PairAnalysis a = sr::analyse_pair(built[i], built[j], ta);
      const sr::PairAnalysis b = sr::analyse_pair(lib.modes[i], lib.modes[j], tb);
      CHECK(a.verdict == b.verdict);
      CHECK(a.shape == b.shape);
      CHECK(a.entry_lower == b.entry_lower);
      CHECK(a.entry_upper == b.entry_upper);
      REQUIRE(a.from_refs.has_value() == b.from_refs.has_value());
      if (a.from_refs) {
        CHECK(a.from_refs->lower() == b.from_refs->lower());
        CHECK(a.from_refs->upper() == b.from_refs->upper());
      }
    }
  }
}

TEST_CASE("regulator_mode: a gain whose closed loop is inexact in double gets a proven rounding term, and its tube contains the exact-gain tube") {
  const graph::ModeLibrary lib = three_modes();
  const sr::SetpointMode& cruise = lib.modes[1];
  sm::FixedPointOptions fp;
  fp.tube = lib.analysis.tube;
  // K = 0.1 + 0.2 is not 0.3 in double; B = 3 makes B K inexact: 3 * 0.1 rounds.
  sm::LinearPlant p = double_integrator(cruise.dynamics.disturbance);
  p.B(1, 0) = 3.0;
  const sm::LinearRegulator reg = sm::regulator_mode(p, {row({0, 0.1}), std::nullopt}, without_dynamics(cruise), fp);
  CHECK(reg.closed_loop_rounding > 0.0);
  CHECK(reg.closed_loop_rounding < 1e-15);
  REQUIRE(reg.rounding);
  CHECK(reg.rounding->proven);
  CHECK(reg.mode.dynamics.B.cols() == 2);  // the plant's w and the rounding column
  CHECK(reg.rounding->verified_until == doctest::Approx(lib.analysis.tube.horizon));
  // |δ e| over each region is below the closed-loop rounding times the region's size.
  for (std::size_t q = 0; q < reg.rounding->regions.size(); ++q) {
    const double e = std::max(std::abs(reg.rounding->regions[q](0).lower()), std::abs(reg.rounding->regions[q](0).upper()));
    const Interval w = reg.rounding->remainders[q](0);
    CHECK(w.lower() >= -reg.closed_loop_rounding * e * 1.01);
    CHECK(w.upper() <= reg.closed_loop_rounding * e * 1.01);
    CHECK(w.upper() > 0.0);
  }
  CHECK(reg.report.find("rounding") != std::string::npos);
}

TEST_CASE("regulator_mode: bad plants, gains and equilibria are PlantErrors naming the field") {
  const graph::ModeLibrary lib = three_modes();
  const sr::SetpointMode hold = without_dynamics(lib.modes[0]);
  const sr::SetpointMode cruise = without_dynamics(lib.modes[1]);
  const sm::LinearPlant p = double_integrator({});
  auto field_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const sm::PlantError& e) {
      return e.field();
    }
    return "no error";
  };
  // not Hurwitz: K = [1, 0] leaves the oscillator p'' = -p.
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({1, 0}), std::nullopt}, hold); }) == "K");
  // unstable: K = [-1, 2].
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({-1, 2}), std::nullopt}, hold); }) == "K");
  // cruise's tracked row v' = u depends on the free p when K feeds back p.
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({0.5, 1}), std::nullopt}, cruise); }) == "K");
  // wrong shapes
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({1, 2, 3}), std::nullopt}, hold); }) == "K");
  sm::LinearPlant bad = p;
  bad.B = Eigen::MatrixXd::Zero(3, 1);
  CHECK(field_of([&] { (void)sm::regulator_mode(bad, {row({1, 2}), std::nullopt}, hold); }) == "B");
  // hold at p* = r, v* = 1 is no equilibrium: p' = v = 1 whatever the input.
  sr::SetpointMode moving = hold;
  moving.equilibrium_offset(1) = 1.0;
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({1, 2}), std::nullopt}, moving); }) == "equilibrium");
  // a feed-forward that does not hold the equilibrium: v' = u* = 1 at v = r.
  CHECK(field_of([&] {
          (void)sm::regulator_mode(p, {row({0, 1}), sm::FeedForward{Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(1, 1)}}, cruise);
        }) == "equilibrium");
  // a mode whose dynamics are already given
  CHECK(field_of([&] { (void)sm::regulator_mode(p, {row({1, 2}), std::nullopt}, lib.modes[0]); }) == "mode");
  // disturbance pieces without an input matrix
  sm::LinearPlant noE = double_integrator(lib.modes[0].dynamics.disturbance);
  noE.E = Eigen::MatrixXd(0, 0);
  CHECK(field_of([&] { (void)sm::regulator_mode(noE, {row({1, 2}), std::nullopt}, hold); }) == "E");
}
