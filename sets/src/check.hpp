#pragma once
// Input validation shared by the sets sources (private header).

#include <Eigen/Core>

#include "kernels.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string_view>

namespace switchyard::detail {

[[noreturn]] inline void fail(const std::string& message) { throw std::invalid_argument(message); }

template <class Derived>
void require_finite(const Eigen::DenseBase<Derived>& m, std::string_view what) {
  // The fast kernel reads size() doubles from data(): only for contiguous storage (unit inner
  // stride, no gap between the outer slices); other expressions take Eigen's allFinite.
  bool finite;
  if constexpr (static_cast<bool>(Derived::Flags & Eigen::DirectAccessBit)) {
    const auto& d = m.derived();
    const bool contiguous = d.innerStride() == 1 && (d.outerSize() <= 1 || d.outerStride() == d.innerSize());
    finite = contiguous ? kernels::all_finite(d.data(), d.size()) : m.allFinite();
  } else {
    finite = m.allFinite();
  }
  if (!finite) fail(fmt::format("{}: expected finite entries (no NaN or infinity)", what));
}

inline void require_same_dim(Eigen::Index expected, Eigen::Index got, std::string_view what) {
  if (expected != got)
    fail(fmt::format("{}: dimension mismatch, expected {} but got {}", what, expected, got));
}

inline void require_positive_dim(Eigen::Index n, std::string_view what) {
  if (n < 1) fail(fmt::format("{}: expected dimension >= 1, got {}", what, n));
}

}  // namespace switchyard::detail
