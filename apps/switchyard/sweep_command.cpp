// switchyard sweep: R^ij sampled on a grid of reference pairs (consistent_switch for each).

#include <atomic>
#include <cmath>

#include <tbb/parallel_for.h>

#include <switchyard/reach/sweep.hpp>

#include "cli.hpp"

#ifdef SWITCHYARD_HAVE_MPI
#include "mpi/sweep_mpi.hpp"
#endif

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

// What every rank of a sweep computes from the arguments: the pair, its tube, the grid.
struct Sweep {
  sg::ModeLibrary lib;
  std::uint32_t i = 0, j = 0;
  Eigen::Index di = 0, dj = 0;
  int grid = 1;
  std::size_t count = 0;
  sg::BuildOptions options;
  sr::ModeTube tube;
  sr::PairAnalysis pa;
  Box wi, wj;

  const sr::SetpointMode& from() const { return lib.modes[i]; }
  const sr::SetpointMode& to() const { return lib.modes[j]; }
  // The references of grid point c: coordinate k of (r_i, r_j) takes grid step (c / grid^k) % grid.
  void references(std::size_t c, Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    x.resize(di);
    y.resize(dj);
    for (Eigen::Index k = 0; k < di + dj; ++k) {
      const int gk = static_cast<int>(c % static_cast<std::size_t>(grid));
      c /= static_cast<std::size_t>(grid);
      if (k < di) {
        x(k) = axis(wi, k, gk, grid);
      } else {
        y(k - di) = axis(wj, k - di, gk, grid);
      }
    }
  }
  sr::ConsistencyResult point(std::size_t c) const {
    Eigen::VectorXd x, y;
    references(c, x, y);
    return sr::consistent_switch(from(), to(), x, y, tube, {options.pair.horizon});
  }
};

// Loads the library and computes the tube and the pair analysis (whose table the points then
// use from the tube's cache).
Sweep prepare(const SweepArgs& a) {
  sg::ModeLibrary lib = load(a.library);
  const std::uint32_t i = mode_index(lib, a.from, "--from"), j = mode_index(lib, a.to, "--to");
  const sr::SetpointMode& mi = lib.modes[i];
  const sr::SetpointMode& mj = lib.modes[j];
  const Eigen::Index di = mi.reference_dim(), dj = mj.reference_dim();
  const double total = std::pow(static_cast<double>(a.grid), static_cast<double>(di + dj));
  if (total > 1e6)
    throw ExitWith{kUsage, fmt::format("--grid {}: {}^{} = {:.4g} reference pairs is more than 10^6", a.grid, a.grid, di + dj, total)};
  sg::BuildOptions o = a.analysis.options(lib);
  sr::ModeTube tube = sr::mode_tube(mi, o.tube);
  sr::PairAnalysis pa = sr::analyse_pair(mi, mj, tube, o.pair);
  Box wi = sr::sweep_window(mi.references, a.extent), wj = sr::sweep_window(mj.references, a.extent);
  return Sweep{std::move(lib), i, j, di, dj, a.grid, static_cast<std::size_t>(total), std::move(o), std::move(tube), std::move(pa),
               std::move(wi), std::move(wj)};
}

// The summary and the CSV (one row per point, in grid order).
void report(const Out& out, const Sweep& s, const std::vector<sr::ConsistencyResult>& results, sg::OutputFile* csv_out) {
  const sr::SetpointMode& mi = s.from();
  const sr::SetpointMode& mj = s.to();
  std::size_t nc = 0, nn = 0, nu = 0;
  std::string csv;
  for (Eigen::Index k = 0; k < s.di; ++k) csv += fmt::format("r_{}_{},", mi.name, k);
  for (Eigen::Index k = 0; k < s.dj; ++k) csv += fmt::format("r_{}_{},", mj.name, k);
  csv += "verdict,entry_lower,entry_upper\n";
  Eigen::VectorXd x, y;
  for (std::size_t c = 0; c < s.count; ++c) {
    const auto& r = results[c];
    nc += r.verdict == sr::Consistency::Consistent;
    nn += r.verdict == sr::Consistency::NotConsistent;
    nu += r.verdict == sr::Consistency::Unknown;
    s.references(c, x, y);
    for (Eigen::Index k = 0; k < s.di; ++k) csv += fmt::format("{},", x(k));
    for (Eigen::Index k = 0; k < s.dj; ++k) csv += fmt::format("{},", y(k));
    csv += fmt::format("{},{},{}\n", sr::to_string(r.verdict), r.entry_lower, r.entry_upper);
  }
  out("sweep ({}, {}): {} reference pairs: {} {}, {} {}, {} {}\n", mi.name, mj.name, s.count, nc,
      sr::to_string(sr::Consistency::Consistent), nn, sr::to_string(sr::Consistency::NotConsistent), nu,
      sr::to_string(sr::Consistency::Unknown));
  out("analyse_pair: R^ij is {}{}: {}\n", sr::to_string(s.pa.shape),
      s.pa.from_refs && s.pa.to_refs ? fmt::format(" ({} x {})", g6(*s.pa.from_refs), g6(*s.pa.to_refs)) : std::string(),
      s.pa.reason);
  Outputs::write(csv_out, csv_out != nullptr ? csv : std::string());
}

#ifdef SWITCHYARD_HAVE_MPI
// Under mpirun: every rank prepares the same sweep; rank 0 hands out chunks of points, computes
// chunks itself and writes the outputs (run_rank: any error ends the whole job).
int run_sweep_mpi(const SweepArgs& a, const MpiSession& mpi) {
  if (mpi.rank() != 0) {
    const Sweep s = prepare(a);
    serve_sweep_points_mpi(mpi, s.count, [&s](std::size_t c) { return s.point(c); });
    return kOk;
  }
  Outputs outputs({a.library});
  sg::OutputFile* csv_out = outputs.add("--csv", a.csv);
  const Out out{outputs.any_stdout()};
  const Sweep s = prepare(a);
  Progress progress(fmt::format("sweeping {} reference pairs on {} ranks", s.count, mpi.size()));
  WorkQueueStats stats;
  const std::vector<sr::ConsistencyResult> results = sweep_points_mpi_root(
      mpi, s.count, [&s](std::size_t c) { return s.point(c); }, [&progress](std::size_t d, std::size_t t) { progress(d, t); }, stats);
  progress.finish();
  report(out, s, results, csv_out);
  out("mpi: {} ranks ({} threads each), chunks computed per rank: {}; sent {} bytes, received {} bytes for {} points\n", mpi.size(),
      mpi.threads_per_rank(), fmt::join(stats.items_per_rank, " "), stats.bytes_sent, stats.bytes_received, s.count);
  outputs.commit();
  return kOk;
}
#endif

int run_sweep(const SweepArgs& a) {
#ifdef SWITCHYARD_HAVE_MPI
  const MpiSession mpi;
  if (mpi.active()) return run_rank(mpi, [&] { return run_sweep_mpi(a, mpi); });
#endif
  Outputs outputs({a.library});
  sg::OutputFile* csv_out = outputs.add("--csv", a.csv);
  const Out out{outputs.any_stdout()};
  const Sweep s = prepare(a);
  std::vector<sr::ConsistencyResult> results(s.count);
  Progress progress(fmt::format("sweeping {} reference pairs", s.count));
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, s.count, [&](std::size_t c) {
    results[c] = s.point(c);
    progress(++done, s.count);
  });
  progress.finish();
  report(out, s, results, csv_out);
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
