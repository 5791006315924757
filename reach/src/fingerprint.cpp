// A content fingerprint of a mode or set: the keys of the tube's caches.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "pair_table.hpp"

namespace switchyard::reach::detail {
namespace {

// A content fingerprint of a mode (the cache key): everything the table depends on.
void mix(std::uint64_t& h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
}
void mix_d(std::uint64_t& h, double d) {
  std::uint64_t v;
  static_assert(sizeof(v) == sizeof(d));
  std::memcpy(&v, &d, sizeof(v));
  mix(h, v);
}
// (a Ref: vectors are read in place, not copied into a temporary matrix; fingerprints are taken
// per pair of a graph build)
void mix_m(std::uint64_t& h, const Eigen::Ref<const Eigen::MatrixXd>& M) {
  mix(h, static_cast<std::uint64_t>(M.rows()));
  mix(h, static_cast<std::uint64_t>(M.cols()));
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) mix_d(h, M(i, j));
}
void mix_set(std::uint64_t& h, const ProductSet& s) {
  mix(h, static_cast<std::uint64_t>(s.dim()));
  for (const auto& e : s.blocks()) {
    for (auto c : e.coords) mix(h, static_cast<std::uint64_t>(c));
    mix(h, e.set.index());
    std::visit(
        [&](const auto& b) {
          using T = std::decay_t<decltype(b)>;
          if constexpr (std::is_same_v<T, Box>) {
            mix_m(h, b.lower());
            mix_m(h, b.upper());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          } else if constexpr (std::is_same_v<T, Ball>) {
            mix_m(h, b.center());
            mix_d(h, b.radius());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          } else if constexpr (std::is_same_v<T, Zonotope>) {
            mix_m(h, b.center());
            mix_m(h, b.generators());
          } else {
            mix_m(h, b.A());
            mix_m(h, b.b());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          }
        },
        e.set);
  }
}
}  // namespace

std::string fingerprint(const SetpointMode& m) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : m.name) mix(h, static_cast<std::uint64_t>(static_cast<unsigned char>(c)));
  for (auto c : m.tracked) mix(h, static_cast<std::uint64_t>(c));
  mix_m(h, m.equilibrium_offset);
  mix_m(h, m.equilibrium_map);
  mix_m(h, m.initial_shift);
  mix_set(h, m.initial_base);
  mix_set(h, m.constraints);
  return fmt::format("{}#{:016x}", m.name, h);
}

std::uint64_t content_hash(const ProductSet& s) {
  std::uint64_t h = 1469598103934665603ULL;
  mix_set(h, s);
  return h;
}

}  // namespace switchyard::reach::detail
