// The analysis settings a Python call runs with: the library's [analysis] with the keyword
// overrides applied (step, horizon, pair_horizon, max_order, product_cover), validated as the
// loader validates a file's and as the command line's --step, --horizon, ... are.
#pragma once

#include <optional>

#include <switchyard/graph/library.hpp>
#include <switchyard/reach/tube_limits.hpp>

namespace switchyard::python {

struct Overrides {
  std::optional<double> step, horizon, pair_horizon;
  std::optional<int> max_order;
  std::optional<bool> product_cover;

  /// The settings with the overrides; throws std::invalid_argument (Python's ValueError)
  /// for a value the loader would refuse. Tube limits are the caller's to check, for the
  /// modes it will compute tubes of (check_tube_limits).
  graph::AnalysisSettings settings(const graph::ModeLibrary& lib) const {
    graph::AnalysisSettings s = lib.analysis;
    if (step) s.tube.step = *step;
    if (horizon) s.tube.horizon = *horizon;
    if (pair_horizon) s.pair_horizon = *pair_horizon;
    if (max_order) s.tube.max_order = *max_order;
    if (product_cover) s.product_cover = *product_cover;
    graph::validate_analysis(s);
    return s;
  }

  /// settings(lib), with every mode's tube limits checked (a whole-library analysis).
  graph::AnalysisSettings apply(const graph::ModeLibrary& lib) const {
    graph::AnalysisSettings s = settings(lib);
    for (const auto& m : lib.modes) reach::check_tube_limits(m, s.tube);
    return s;
  }
};

}  // namespace switchyard::python
