// switchyard check: load and validate a library, compute every mode's tube, print a summary.

#include <atomic>
#include <chrono>
#include <optional>

#include <tbb/parallel_for.h>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/reach/invariance.hpp>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct CheckArgs {
  std::string library;
  AnalysisFlags analysis;
};

int run_check(const CheckArgs& a) {
  const Out out;
  const sg::ModeLibrary lib = load(a.library);
  const sg::BuildOptions o = a.analysis.options(lib);
  out("{}: {} modes over [{}]: {}\n", a.library, lib.modes.size(), fmt::join(lib.states, ", "), fmt::join(lib.mode_names(), ", "));
  // Modes given as a plant and a gain ([mode.plant]): what the loader computed.
  for (const auto& m : lib.modes) {
    const auto d = lib.derivations.find(m.name);
    if (d == lib.derivations.end()) continue;
    out("mode[{}]: computed from [mode.plant]:\n", m.name);
    std::string_view rest = d->second;
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      out("  {}\n", rest.substr(0, nl));
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    }
  }
  // The tubes are what `graph` computes first: a library that check accepts is one whose
  // tubes exist. Any failure here is a bug of the loader's limits, reported with the mode.
  std::vector<std::string> failures(lib.modes.size());
  std::vector<sr::InvarianceResult> invariance(lib.modes.size());
  Progress progress(fmt::format("computing {} tubes", lib.modes.size()));
  std::atomic<std::size_t> done{0};
  const auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(std::size_t{0}, lib.modes.size(), [&](std::size_t q) {
    std::optional<sr::ModeTube> tube;
    try {
      tube = sr::mode_tube(lib.modes[q], o.tube);
    } catch (const std::exception& e) {
      failures[q] = e.what();
    }
    // Assumption 1, as graph computes it (the same tube reuse and the same longer tube).
    if (tube) invariance[q] = sg::mode_assumption1(lib.modes[q], o.tube, &*tube);
    progress(++done, lib.modes.size());
  });
  progress.finish();
  for (std::size_t q = 0; q < failures.size(); ++q) {
    if (!failures[q].empty()) throw ExitWith{kBadLibrary, fmt::format("{}: mode[{}]: its tube cannot be computed: {}", a.library, lib.modes[q].name, failures[q])};
  }
  out("tubes: {} computed in {:.3f} s (step {:.6g} s, horizon {:.6g} s, max_order {})\n", lib.modes.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), o.tube.step, o.tube.horizon, o.tube.max_order);
  // Assumption 1 (every trajectory from S_i(r) stays in X_i for all t >= 0), per mode.
  std::size_t unproven = 0;
  for (std::size_t q = 0; q < lib.modes.size(); ++q) {
    const sr::InvarianceResult& r = invariance[q];
    unproven += r.verdict == sr::InvarianceVerdict::Unknown;
    const std::string where = r.references ? fmt::format(" for r in [{:.6g}] .. [{:.6g}]", fmt::join(r.references->lower(), ", "),
                                                         fmt::join(r.references->upper(), ", "))
                                           : std::string();
    out("assumption 1: {}: {}{}: {}\n", lib.modes[q].name, sr::to_string(r.verdict), where, r.reason);
  }
  std::size_t part = 0;
  for (const auto& r : invariance) part += r.verdict == sr::InvarianceVerdict::ProvenOnPart;
  if (unproven + part > 0)
    out("assumption 1: proven on part of R_i for {} and nowhere for {} of {} modes: graph and plan use only the proven references{}\n",
        part, unproven, lib.modes.size(), unproven > 0 ? " (a mode proven nowhere has no transitions and no plan starts or ends in it)" : "");
  return kOk;
}

}  // namespace

Command add_check_command(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand("check", "load and validate a mode library, compute its tubes, print a summary");
  cmd->add_option("library", a->library, "mode library file (TOML)")->required();
  a->analysis.add(cmd);
  return {cmd, [a] { return run_check(*a); }};
}

}  // namespace switchyard::cli
