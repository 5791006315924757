// switchyard sweep: R^ij sampled on a grid of reference pairs (consistent_switch for each).

#include <atomic>
#include <cmath>

#include <tbb/parallel_for.h>

#include <switchyard/reach/sweep.hpp>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct SweepArgs {
  std::string library, from, to;
  std::optional<std::string> csv;
  int grid = 5;
  double extent = 10.0;
  AnalysisFlags analysis;
};

/// Grid point g of `grid` on coordinate k of the window (reach::sweep_window).
double axis(const Box& window, Eigen::Index k, int g, int grid) {
  const double lo = window.lower()(k), hi = window.upper()(k);
  return grid == 1 ? (lo + hi) / 2 : lo + (hi - lo) * g / (grid - 1);
}

int run_sweep(const SweepArgs& a) {
  Outputs outputs({a.library});
  sg::OutputFile* csv_out = outputs.add("--csv", a.csv);
  const Out out{outputs.any_stdout()};
  const sg::ModeLibrary lib = load(a.library);
  const std::uint32_t i = mode_index(lib, a.from, "--from"), j = mode_index(lib, a.to, "--to");
  const sr::SetpointMode& mi = lib.modes[i];
  const sr::SetpointMode& mj = lib.modes[j];
  const Eigen::Index di = mi.reference_dim(), dj = mj.reference_dim(), d = di + dj;
  const double total = std::pow(static_cast<double>(a.grid), static_cast<double>(d));
  if (total > 1e6) throw ExitWith{kUsage, fmt::format("--grid {}: {}^{} = {:.4g} reference pairs is more than 10^6", a.grid, a.grid, d, total)};
  const sg::BuildOptions o = a.analysis.options(lib);
  const sr::ModeTube tube = sr::mode_tube(mi, o.tube);
  const sr::PairAnalysis pa = sr::analyse_pair(mi, mj, tube, o.pair);
  const auto count = static_cast<std::size_t>(total);
  std::vector<sr::ConsistencyResult> results(count);
  std::vector<Eigen::VectorXd> ri(count), rj(count);
  const Box wi = sr::sweep_window(mi.references, a.extent), wj = sr::sweep_window(mj.references, a.extent);
  Progress progress(fmt::format("sweeping {} reference pairs", count));
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t c) {
    std::size_t rest = c;
    Eigen::VectorXd x(di), y(dj);
    for (Eigen::Index k = 0; k < d; ++k) {
      const int gk = static_cast<int>(rest % static_cast<std::size_t>(a.grid));
      rest /= static_cast<std::size_t>(a.grid);
      if (k < di) {
        x(k) = axis(wi, k, gk, a.grid);
      } else {
        y(k - di) = axis(wj, k - di, gk, a.grid);
      }
    }
    results[c] = sr::consistent_switch(mi, mj, x, y, tube, {o.pair.horizon});
    ri[c] = x;
    rj[c] = y;
    progress(++done, count);
  });
  progress.finish();
  std::size_t nc = 0, nn = 0, nu = 0;
  std::string csv;
  for (Eigen::Index k = 0; k < di; ++k) csv += fmt::format("r_{}_{},", mi.name, k);
  for (Eigen::Index k = 0; k < dj; ++k) csv += fmt::format("r_{}_{},", mj.name, k);
  csv += "verdict,entry_lower,entry_upper\n";
  for (std::size_t c = 0; c < count; ++c) {
    const auto& r = results[c];
    nc += r.verdict == sr::Consistency::Consistent;
    nn += r.verdict == sr::Consistency::NotConsistent;
    nu += r.verdict == sr::Consistency::Unknown;
    for (Eigen::Index k = 0; k < di; ++k) csv += fmt::format("{},", ri[c](k));
    for (Eigen::Index k = 0; k < dj; ++k) csv += fmt::format("{},", rj[c](k));
    csv += fmt::format("{},{},{}\n", sr::to_string(r.verdict), r.entry_lower, r.entry_upper);
  }
  out("sweep ({}, {}): {} reference pairs: {} {}, {} {}, {} {}\n", mi.name, mj.name, count, nc,
      sr::to_string(sr::Consistency::Consistent), nn, sr::to_string(sr::Consistency::NotConsistent), nu,
      sr::to_string(sr::Consistency::Unknown));
  out("analyse_pair: R^ij is {}{}: {}\n", sr::to_string(pa.shape),
      pa.from_refs && pa.to_refs ? fmt::format(" ({} x {})", g6(*pa.from_refs), g6(*pa.to_refs)) : std::string(),
      pa.reason);
  Outputs::write(csv_out, csv_out != nullptr ? csv : std::string());
  outputs.commit();
  return kOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "sample R^ij on a grid of reference pairs (consistent_switch for each)");
  cmd->add_option("library", a->library, "mode library file (TOML)")->required();
  cmd->add_option("--from", a->from, "mode i")->required();
  cmd->add_option("--to", a->to, "mode j")->required();
  cmd->add_option("--grid", a->grid, "points per reference coordinate")->check(CLI::Range(1, 1000));
  cmd->add_option("--extent", a->extent, "half-width of the window used for an unbounded reference coordinate")->check(kFinitePositive);
  cmd->add_option("--csv", a->csv, "write one row per reference pair to FILE ('-': stdout)");
  a->analysis.add(cmd);
  return {cmd, [a] { return run_sweep(*a); }};
}

}  // namespace switchyard::cli
