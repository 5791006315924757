#pragma once
// The computed data behind the paper's figures, and the building blocks that turn it into
// drawings: projections of product sets, the state set of a mode tube at a sample time for a
// given reference, the consistent graph as a render::GraphSpec, and one builder per figure.
// Everything drawn comes from here; nothing is tabulated.

#include <array>
#include <cstddef>
#include <optional>
#include <variant>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/helicopter/modes.hpp>
#include <switchyard/helicopter/simulation.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/reach/tube_at_reference.hpp>
#include <switchyard/render/figure.hpp>
#include <switchyard/render/graph_drawing.hpp>
#include <switchyard/render/style.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::figures {

/// How much to compute. The defaults are the paper's figures; tests use `fast()` (modes without
/// the remainder fixed point, a short tube horizon), which keeps every computation real but
/// cheap.
struct DataOptions {
  bool with_remainder = true;      ///< build_modes (sound remainder); false: paper_mode_without_remainder + mode_tube
  reach::TubeOptions tube;         ///< only used when with_remainder is false
  bool with_graph = true;          ///< the N² pair analyses and Algorithm 1 (Fig. 2 / 6)
  int fan_runs = 8;                ///< extra nonlinear runs from S_1(r_1) for Fig. 3
  double final_dwell = 20.0;       ///< how long the last mode runs in the simulations

  static DataOptions fast();
};

/// The paper's choices (Section 5) and everything computed from them.
struct PaperData {
  std::vector<helicopter::HelicopterMode> modes;  ///< hover, cruise, ascend, descend
  /// Modes whose remainder fixed point was not proven: their tube (and the graph built from it)
  /// is the tube of the linearised closed loop without the remainder, not a bound for the
  /// nonlinear plant. The figures and the README say so.
  std::vector<std::string> linearised;
  Eigen::Vector2d r1{0.0, 0.0};                   ///< r_1 ∈ R_1^12
  Eigen::Vector2d r2{2.0, 0.0};                   ///< r_2 ∈ R_2^12 ∩ R_2^23
  Eigen::Vector2d r3{3.0, -1.0};                  ///< r_3 ∈ R_3^23
  reach::ConsistencyResult c12;                   ///< (q1, q2) for (r_1, r_2)
  reach::ConsistencyResult c23;                   ///< (q2, q3) for (r_2, r_3)
  std::optional<std::size_t> inside12;            ///< first_sample_inside for (q1, q2)
  std::optional<std::size_t> inside23;            ///< first_sample_inside for (q2, q3)
  std::vector<reach::PairAnalysis> pairs;         ///< N x N, row-major (empty without the graph)
  std::optional<graph::ConsistentGraph> graph;
  /// The graph is that of the linearised modes (no remainder), because the sound analysis
  /// proved no transition: Fig. 6 then says so in its title.
  bool graph_linearised = false;
  std::size_t sound_transitions = 0;  ///< transitions the analysis of `modes` proved
  helicopter::NonlinearRun run;                   ///< the Section 5 simulation, q1 -> q2 -> q3
  std::vector<helicopter::NonlinearRun> fan;      ///< more runs of the same plan from S_1(r_1) x S_in (Fig. 3)
  std::vector<Eigen::VectorXd> fan_initial;       ///< their initial states
  std::vector<helicopter::NonlinearRun> hover_flows;  ///< hover alone from the boundary of S_1(r_1) (Fig. 1)
};

/// Computes the data (prints nothing). Throws std::runtime_error when a step fails.
PaperData compute_paper_data(const DataOptions& options = {});

// --- building blocks ----------------------------------------------------------------------

/// The projection of a ProductSet on two state coordinates, exactly: the block's own projection
/// (Ball, Box or Zonotope) when both coordinates lie in one block; otherwise the product of the
/// two 1-D projections (a box, infinite where a coordinate is free).
using Projected = std::variant<Ball, Box, Zonotope>;
Projected project_product(const ProductSet& set, std::array<Eigen::Index, 2> coords);

/// S_i(r) = initial_base ⊕ {initial_shift r} of a mode as a ProductSet (blocks translated).
ProductSet initial_set(const reach::SetpointMode& mode, const Eigen::VectorXd& r);

/// The position of state coordinate `state` in the mode's tracked coordinates, if tracked.
std::optional<Eigen::Index> tracked_position(const reach::SetpointMode& mode, Eigen::Index state);

// The tube for one reference: reach::state_set_at / segment_set_at (tube_at_reference.hpp).

/// The interval [lo, hi] of one coordinate (index into the zonotope) of a zonotope.
std::array<double, 2> coordinate_range(const Zonotope& z, Eigen::Index coord);

/// The first tube sample whose state set (for r_from) lies in S_to(r_to), proven by sets'
/// containment on the tracked coordinates of `from` (a block of S_to over an untracked
/// coordinate can never contain it); nullopt when no sample does. This is the tube part of the
/// consistency test only (the constraints X_from are reach's part).
std::optional<std::size_t> first_sample_inside(const reach::SetpointMode& from, const reach::ModeTube& tube,
                                               const Eigen::VectorXd& r_from, const reach::SetpointMode& to,
                                               const Eigen::VectorXd& r_to);

/// The sample index of the tube closest to time t (clamped to the tube).
std::size_t sample_at(const reach::ModeTube& tube, double t);

/// The consistent graph as a GraphSpec: one cluster per mode ("q_1: hover"), one node per
/// submode (exit q_i^{ij} and entry q_j^{ij}; self-transitions mark the entry copy with a
/// prime), Primary edges for transitions, Secondary (dashed) edges for submode links.
render::GraphSpec graph_spec(const graph::ConsistentGraph& g);

/// The paper's mode label q_i (markup) for mode index i (0-based).
std::string mode_markup(std::size_t index);

// --- one builder per figure (see figures/README.md for what each shows) ---------------------

render::Figure figure1(const PaperData& d);
render::Figure figure3(const PaperData& d);
render::Figure figure4(const PaperData& d);  ///< (a) the p_x plane, (b) the p_z plane
render::Figure figure5a(const PaperData& d);
render::Figure figure5b(const PaperData& d);
render::Figure figure6(const PaperData& d);               ///< Fig. 2 / 6 (needs the graph)
render::Figure figure7_views(const PaperData& d);
render::Figure figure7_time_series(const PaperData& d);

/// figures/README.md for the given data (computed numbers quoted), deterministic.
std::string readme_text(const PaperData& d);

}  // namespace switchyard::figures
