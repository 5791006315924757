#include <switchyard/graph/synth.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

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

namespace {

// Names of channel c's position and rate, and its hold / rate tags.
struct ChannelNames {
  std::string position, rate, hold_tag, rate_tag;
};
ChannelNames channel_names(int c) {
  if (c == 0) return {"y", "vy", "LOC", "TRK"};
  if (c == 1) return {"h", "vh", "ALT", "VS"};
  return {fmt::format("z{}", c), fmt::format("vz{}", c), fmt::format("CH{}_", c), fmt::format("CR{}_", c)};
}

// Distinct index tuples per mode need per_axis^(channels + 1) >= modes; the published family
// (2 channels) takes the cube root.
std::size_t axes_per_channel(std::size_t modes, int channels) {
  const double n = static_cast<double>(modes);
  const double root = channels == 2 ? std::cbrt(n) : std::pow(n, 1.0 / (channels + 1));
  return static_cast<std::size_t>(std::ceil(root)) + 2;
}

std::string variant_words(const SynthOptions& o) {
  std::string s;
  if (o.channels != 2) s += fmt::format(", {} channels", o.channels);
  if (!o.hold_ball) s += ", square holds";
  if (o.disturbance != 0.01) s += fmt::format(", disturbance {}", o.disturbance);
  return s;
}

}  // namespace

ModeLibrary synthetic_library(std::size_t modes, std::uint64_t seed, const SynthOptions& options) {
  if (modes == 0) throw std::invalid_argument("synthetic_library: expected at least one mode");
  if (options.channels < 1 || options.channels > 4)
    throw std::invalid_argument(fmt::format("synthetic_library: channels must be 1 to 4, got {}", options.channels));
  if (!(options.disturbance >= 0) || !std::isfinite(options.disturbance))
    throw std::invalid_argument(fmt::format("synthetic_library: disturbance must be finite and >= 0, got {}", options.disturbance));
  const int channels = options.channels;
  const auto nc = static_cast<std::size_t>(channels);
  SplitMix rng{seed};
  const std::size_t per_axis = axes_per_channel(modes, channels);
  std::vector<std::vector<Axis>> chan(nc);
  std::vector<Axis> spd;
  for (std::size_t k = 0; k < per_axis; ++k) {
    for (int c = 0; c < channels; ++c) {
      const ChannelNames names = channel_names(c);
      chan[static_cast<std::size_t>(c)].push_back(
          make_axis(rng, true, 6.0, c == 0 ? 5.0 : 4.0, names.hold_tag.c_str(), names.rate_tag.c_str(), k));
    }
    Axis s = make_axis(rng, false, 0, 0, "", "SPD", k);
    const double c = std::round(rng.uni(40.0, 70.0));  // airspeed band
    const double w = std::round(rng.uni(2.0, 8.0));
    s.lo = c - w / 2;
    s.hi = c + w / 2;
    spd.push_back(s);
  }
  std::set<std::vector<std::size_t>> used;
  ModeLibrary lib;
  lib.name = fmt::format("synthetic flight guidance, {} modes, seed {}{}", modes, seed, variant_words(options));
  lib.description = "switchyard synth: products of lateral (TRK rate / LOC hold), vertical (VS rate / ALT hold) and speed (SPD) regulators";
  for (int c = 0; c < channels; ++c) {
    const ChannelNames names = channel_names(c);
    lib.states.push_back(names.position);
    lib.states.push_back(names.rate);
  }
  lib.states.push_back("V");
  const auto n = static_cast<Index>(2 * channels + 1), m = static_cast<Index>(channels + 1);
  const Index speed = n - 1;
  const double inf = std::numeric_limits<double>::infinity();
  while (lib.modes.size() < modes) {
    std::vector<std::size_t> key(nc + 1);
    for (auto& v : key) v = rng.below(per_axis);
    if (!used.insert(key).second) continue;
    const Axis& sp = spd[key[nc]];
    std::vector<Index> tracked;
    Eigen::MatrixXd map = Eigen::MatrixXd::Zero(n, m), shift = Eigen::MatrixXd::Zero(n, m);
    ProductSet initial(n), constraints(n);
    std::vector<Eigen::MatrixXd> blocks;
    Eigen::VectorXd ref_lo(m), ref_hi(m);
    std::string name = fmt::format("m{:04}", lib.modes.size());
    for (int c = 0; c < channels; ++c) {
      const Axis* axis = &chan[static_cast<std::size_t>(c)][key[static_cast<std::size_t>(c)]];
      const Index pos = 2 * c, vel = pos + 1, col = c;
      ref_lo(col) = axis->lo;
      ref_hi(col) = axis->hi;
      name += "_" + axis->tag;
      if (axis->hold) {
        tracked.push_back(pos);
        tracked.push_back(vel);
        map(pos, col) = 1.0;
        shift(pos, col) = 1.0;
        Eigen::MatrixXd A(2, 2);
        const double w = axis->gain;
        A << 0.0, 1.0, -w * w, -2.0 * w;
        blocks.push_back(A);
        if (options.hold_ball)
          initial.add({pos, vel}, Ball(Eigen::Vector2d(0.0, 0.0), 1.0, Boundary::Open));
        else
          initial.add({pos, vel}, Box(Eigen::Vector2d(-0.85, -0.85), Eigen::Vector2d(0.85, 0.85), Boundary::Open));
        constraints.add({vel}, Box(Eigen::VectorXd::Constant(1, -6.0), Eigen::VectorXd::Constant(1, 6.0), Boundary::Open));
      } else {
        tracked.push_back(vel);
        map(vel, col) = 1.0;
        blocks.push_back(Eigen::MatrixXd::Constant(1, 1, -axis->gain));
        initial.add({vel}, Box(Eigen::VectorXd::Constant(1, axis->lo - 0.5), Eigen::VectorXd::Constant(1, axis->hi + 0.5), Boundary::Open));
        constraints.add({vel}, Box(Eigen::VectorXd::Constant(1, axis->lo - 1.5), Eigen::VectorXd::Constant(1, axis->hi + 1.5), Boundary::Open));
      }
    }
    name += "_" + sp.tag;
    ref_lo(m - 1) = sp.lo;
    ref_hi(m - 1) = sp.hi;
    tracked.push_back(speed);
    map(speed, m - 1) = 1.0;
    blocks.push_back(Eigen::MatrixXd::Constant(1, 1, -sp.gain));
    initial.add({speed}, Box(Eigen::VectorXd::Constant(1, sp.lo - 1.0), Eigen::VectorXd::Constant(1, sp.hi + 1.0), Boundary::Open));
    constraints.add({speed}, Box(Eigen::VectorXd::Constant(1, sp.lo - 3.0), Eigen::VectorXd::Constant(1, sp.hi + 3.0), Boundary::Open));
    const auto k = static_cast<Index>(tracked.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
    Index at = 0;
    for (const auto& blk : blocks) {
      A.block(at, at, blk.rows(), blk.cols()) = blk;
      at += blk.rows();
    }
    // A small disturbance on every tracked coordinate.
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(k, k);
    Eigen::MatrixXd G = Eigen::MatrixXd::Identity(k, k) * options.disturbance;
    reach::SetpointMode mode{name,
                             lib.states,
                             Box(ref_lo, ref_hi, Boundary::Closed),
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
