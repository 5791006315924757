// The rules a library's modes and settings obey beyond reach::validate (library.hpp).

#include <switchyard/graph/library.hpp>

#include <cmath>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include <switchyard/reach/tube_limits.hpp>

namespace switchyard::graph {

bool valid_library_name(std::string_view s) {
  if (s.empty() || s.size() > kMaxNameLength) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

void validate_analysis(const AnalysisSettings& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(fmt::format("analysis.{}", what)); };
  if (!(s.tube.step > 0) || !std::isfinite(s.tube.step)) fail(fmt::format("step: expected a finite number > 0, found {}", s.tube.step));
  if (!(s.tube.horizon > 0) || !std::isfinite(s.tube.horizon)) {
    fail(fmt::format("horizon: expected a finite number > 0, found {}", s.tube.horizon));
  }
  if (!(s.pair_horizon > 0)) fail(fmt::format("pair_horizon: expected a number > 0 (or inf), found {}", s.pair_horizon));
  if (s.tube.max_order < kMinMaxOrder || s.tube.max_order > kMaxMaxOrder) {
    fail(fmt::format("max_order: expected an integer in [{}, {}], found {}", kMinMaxOrder, kMaxMaxOrder, s.tube.max_order));
  }
}

void validate_library_mode(const reach::SetpointMode& mode, const AnalysisSettings& settings) {
  if (!valid_library_name(mode.name)) {
    throw std::invalid_argument(fmt::format("mode name \"{}\": expected 1 to {} characters [A-Za-z0-9_]",
                                            mode.name.substr(0, 200), kMaxNameLength));
  }
  reach::validate(mode);
  for (const auto& e : mode.initial_base.blocks()) {
    if (std::holds_alternative<HPolytope>(e.set)) {
      throw std::invalid_argument(fmt::format("mode '{}': an initial-set block is an H-polytope; initial sets are made of box, ball "
                                              "and zonotope blocks (an H-polytope is allowed in constraints)",
                                              mode.name));
    }
  }
  reach::check_tube_limits(mode, settings.tube);
}

}  // namespace switchyard::graph
