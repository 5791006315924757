#pragma once
// The paper's Section 5, computed: the consistent transitions and every rejected pair with its
// reason, the submode graph, the high-altitude takeoff plan, the simulation on the nonlinear
// plant and the Monte Carlo validation; printed side by side with the paper and written as
// JSON. Functions return the data (tubes, trajectories, switch times) for the figures.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/helicopter/modes.hpp>
#include <switchyard/helicopter/simulation.hpp>

namespace switchyard::helicopter {

/// The ten consistent pairs of Section 5, as (from, to) mode indices 0..3 (q1..q4).
std::vector<std::pair<int, int>> paper_transitions();
/// The paper's references for the simulation: r_1 = [0, 0], r_2 = [2, 0], r_3 = [3, -1].
std::vector<SequenceStep> paper_sequence();
inline constexpr double kPaperSwitchTime12 = 20.0;
inline constexpr double kPaperSwitchTime23 = 45.0;

struct PaperOptions {
  Design design;
  RemainderOptions remainder;
  std::size_t monte_carlo_runs = 10000;  ///< 0 skips the Monte Carlo validation
  std::uint64_t seed = 2001;
  bool progress = true;  ///< print stage progress to stderr
};

struct PaperResults {
  std::vector<HelicopterMode> modes;  ///< hover, cruise, ascend, descend (tubes inside)
  graph::ModeLibrary library;
  graph::BuiltGraph built;            ///< pairs (R^ij) and the consistent graph
  graph::PlanResult plan;             ///< hover -> ascend, fewest switches
  /// The paper's references r_1, r_2, r_3 checked against the computed sets.
  bool paper_references_accepted = false;
  std::vector<std::string> reference_checks;  ///< one line per membership test
  /// The simulation of Section 5 on the nonlinear plant with the paper's references:
  NonlinearRun run_first_entry;  ///< switching at the first entry into the next initial set
  NonlinearRun run_dwell;        ///< switching at the tube's guaranteed entry time t*
  std::vector<double> dwell;     ///< the t* used (per switch)
  std::optional<MonteCarloTally> monte_carlo;
  double seconds_modes = 0, seconds_graph = 0, seconds_simulation = 0, seconds_monte_carlo = 0;
};

/// Everything, from scratch (modes with their remainder fixed point, graph, plan, runs).
PaperResults compute_paper_results(const PaperOptions& options = {});

/// The side-by-side table, paper versus computed, as text.
std::string paper_report(const PaperResults& results);
/// The same as JSON text (nlohmann_json).
std::string paper_json(const PaperResults& results);

/// Whether the paper's references were accepted, every pair's verdict is the paper's, the plan is
/// q1 -> q2 -> q3, the simulation reached the last mode and every Monte Carlo run did.
bool matches_paper(const PaperResults& results);

/// Prints paper_report to stdout and writes paper_json to out_dir/paper-results.json
/// (temporary file + rename). Returns 0 when every row matches the paper or differs only where
/// docs/helicopter.md explains it and the validation had no failure, 1 otherwise.
int run_paper(const std::filesystem::path& out_dir);
int run_paper(const std::filesystem::path& out_dir, const PaperOptions& options);

}  // namespace switchyard::helicopter
