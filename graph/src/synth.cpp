#include <switchyard/graph/synth.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

namespace switchyard::graph {

namespace {

using Index = Eigen::Index;

struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    s += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uni(double a, double b) { return a + (b - a) * (static_cast<double>(next() >> 11) * 0x1.0p-53); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

/// One axis regulator: hold (position + rate tracked) or rate (rate tracked, position free).
struct Axis {
  bool hold = false;
  double lo = 0, hi = 0;  ///< reference window / band
  double gain = 1;        ///< first-order rate gain, or natural frequency for holds
  std::string tag;
};

Axis make_axis(SplitMix& rng, bool allow_hold, double hold_range, double rate_range, const char* hold_tag, const char* rate_tag,
               std::size_t k) {
  Axis a;
  a.hold = allow_hold && rng.uni(0, 1) < 0.3;
  if (a.hold) {
    const double c = std::round(rng.uni(-hold_range, hold_range) * 4.0) / 4.0;
    a.lo = c - 0.25;
    a.hi = c + 0.25;
    a.gain = rng.uni(0.4, 0.8);
    a.tag = fmt::format("{}{}", hold_tag, k);
  } else {
    const double c = std::round(rng.uni(-rate_range, rate_range) * 4.0) / 4.0;
    const double w = std::round(rng.uni(0.5, 2.5) * 4.0) / 4.0;
    a.lo = c - w / 2;
    a.hi = c + w / 2;
    a.gain = rng.uni(0.3, 1.0);
    a.tag = fmt::format("{}{}", rate_tag, k);
  }
  return a;
}

}  // namespace

ModeLibrary synthetic_library(std::size_t modes, std::uint64_t seed) {
  if (modes == 0) throw std::invalid_argument("synthetic_library: expected at least one mode");
  SplitMix rng{seed};
  const auto per_axis = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(modes)))) + 2;
  std::vector<Axis> lat, ver, spd;
  for (std::size_t k = 0; k < per_axis; ++k) {
    lat.push_back(make_axis(rng, true, 6.0, 5.0, "LOC", "TRK", k));
    ver.push_back(make_axis(rng, true, 6.0, 4.0, "ALT", "VS", k));
    Axis s = make_axis(rng, false, 0, 0, "", "SPD", k);
    const double c = std::round(rng.uni(40.0, 70.0));  // airspeed band
    const double w = std::round(rng.uni(2.0, 8.0));
    s.lo = c - w / 2;
    s.hi = c + w / 2;
    spd.push_back(s);
  }
  std::set<std::tuple<std::size_t, std::size_t, std::size_t>> used;
  ModeLibrary lib;
  lib.name = fmt::format("synthetic flight guidance, {} modes, seed {}", modes, seed);
  lib.description = "switchyard synth: products of lateral (TRK rate / LOC hold), vertical (VS rate / ALT hold) and speed (SPD) regulators";
  lib.states = {"y", "vy", "h", "vh", "V"};
  const Index n = 5, m = 3;
  const double inf = std::numeric_limits<double>::infinity();
  while (lib.modes.size() < modes) {
    const auto key = std::tuple{rng.below(per_axis), rng.below(per_axis), rng.below(per_axis)};
    if (!used.insert(key).second) continue;
    const Axis& a = lat[std::get<0>(key)];
    const Axis& b = ver[std::get<1>(key)];
    const Axis& c = spd[std::get<2>(key)];
    std::vector<Index> tracked;
    Eigen::MatrixXd map = Eigen::MatrixXd::Zero(n, m), shift = Eigen::MatrixXd::Zero(n, m);
    ProductSet initial(n), constraints(n);
    std::vector<Eigen::MatrixXd> blocks;
    // lateral (y=0, vy=1) and vertical (h=2, vh=3)
    for (auto [axis, pos, col] : {std::tuple{&a, Index{0}, Index{0}}, std::tuple{&b, Index{2}, Index{1}}}) {
      const Index vel = pos + 1;
      if (axis->hold) {
        tracked.push_back(pos);
        tracked.push_back(vel);
        map(pos, col) = 1.0;
        shift(pos, col) = 1.0;
        Eigen::MatrixXd A(2, 2);
        const double w = axis->gain;
        A << 0.0, 1.0, -w * w, -2.0 * w;
        blocks.push_back(A);
        initial.add({pos, vel}, Ball(Eigen::Vector2d(0.0, 0.0), 1.0, Boundary::Open));
        constraints.add({vel}, Box(Eigen::VectorXd::Constant(1, -6.0), Eigen::VectorXd::Constant(1, 6.0), Boundary::Open));
      } else {
        tracked.push_back(vel);
        map(vel, col) = 1.0;
        blocks.push_back(Eigen::MatrixXd::Constant(1, 1, -axis->gain));
        initial.add({vel}, Box(Eigen::VectorXd::Constant(1, axis->lo - 0.5), Eigen::VectorXd::Constant(1, axis->hi + 0.5), Boundary::Open));
        constraints.add({vel}, Box(Eigen::VectorXd::Constant(1, axis->lo - 1.5), Eigen::VectorXd::Constant(1, axis->hi + 1.5), Boundary::Open));
      }
    }
    tracked.push_back(4);
    map(4, 2) = 1.0;
    blocks.push_back(Eigen::MatrixXd::Constant(1, 1, -c.gain));
    initial.add({4}, Box(Eigen::VectorXd::Constant(1, c.lo - 1.0), Eigen::VectorXd::Constant(1, c.hi + 1.0), Boundary::Open));
    constraints.add({4}, Box(Eigen::VectorXd::Constant(1, c.lo - 3.0), Eigen::VectorXd::Constant(1, c.hi + 3.0), Boundary::Open));
    const auto k = static_cast<Index>(tracked.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
    Index at = 0;
    for (const auto& blk : blocks) {
      A.block(at, at, blk.rows(), blk.cols()) = blk;
      at += blk.rows();
    }
    // A small disturbance on every tracked rate (the last coordinate of each block).
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(k, k);
    Eigen::MatrixXd G = Eigen::MatrixXd::Identity(k, k) * 0.01;
    Box refs(Eigen::Vector3d(a.lo, b.lo, c.lo), Eigen::Vector3d(a.hi, b.hi, c.hi), Boundary::Closed);
    (void)inf;
    reach::SetpointMode mode{fmt::format("m{:04}_{}_{}_{}", lib.modes.size(), a.tag, b.tag, c.tag),
                             lib.states,
                             refs,
                             Eigen::VectorXd::Zero(n),
                             map,
                             tracked,
                             reach::ErrorDynamics{A, B, {reach::DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(k), G)}}},
                             initial,
                             shift,
                             constraints};
    lib.modes.push_back(std::move(mode));
  }
  return lib;
}

}  // namespace switchyard::graph
