// switchyard explain: one pair's verdict and the inequality that decided it, in words (and as
// JSON): with both references given (reach::consistent_switch) or over R^ij (analyse_pair).

#include <cmath>
#include <stdexcept>

#include <switchyard/graph/explain_pair.hpp>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct ExplainArgs {
  std::string library, from, to;
  std::vector<double> from_ref, to_ref;
  std::optional<std::string> json;
  AnalysisFlags analysis;
};

int run_explain(const ExplainArgs& a) {
  Outputs outputs({a.library});
  sg::OutputFile* json_out = outputs.add("--json", a.json);
  const Out out{outputs.any_stdout()};
  const sg::ModeLibrary lib = load(a.library);
  const std::uint32_t i = mode_index(lib, a.from, "--from"), j = mode_index(lib, a.to, "--to");
  const sr::SetpointMode& mi = lib.modes[i];
  const sr::SetpointMode& mj = lib.modes[j];
  const auto ri = as_vector(a.from_ref), rj = as_vector(a.to_ref);
  if (ri.has_value() != rj.has_value())
    throw ExitWith{kUsage, "--from-ref and --to-ref: give both (one reference pair) or neither (all of R^ij)"};
  for (auto [r, m, flag] : {std::tuple{&ri, &mi, "--from-ref"}, std::tuple{&rj, &mj, "--to-ref"}})
    if (*r && (*r)->size() != m->reference_dim())
      throw ExitWith{kUsage, fmt::format("{}: mode {} has {} reference components, {} given", flag, m->name, m->reference_dim(), (*r)->size())};
  const sg::BuildOptions o = a.analysis.options(lib);
  const sr::ModeTube tube = sr::mode_tube(mi, o.tube);
  sg::ExplainedPair e;
  try {
    e = sg::explain_pair(lib, i, j, ri, rj, tube, o);
  } catch (const std::invalid_argument& ex) {
    if (!ri) throw;
    throw ExitWith{kBadReference, ex.what()};  // a reference outside R_i or R_j
  }
  out("{}", sg::explained_pair_text(lib, e));
  Outputs::write(json_out, json_out != nullptr ? sg::explained_pair_json(lib, e) : std::string());
  outputs.commit();
  return kOk;
}

}  // namespace

Command add_explain_command(CLI::App& app) {
  auto a = std::make_shared<ExplainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "explain", "one pair's verdict and the inequality that decided it: at given references, or over R^ij");
  cmd->add_option("library", a->library, "mode library file (TOML)")->required();
  cmd->add_option("--from", a->from, "mode i")->required();
  cmd->add_option("--to", a->to, "mode j")->required();
  cmd->add_option("--from-ref", a->from_ref, "reference r_i, comma separated (with --to-ref; write --from-ref=-1,2 for negatives)")
      ->delimiter(',')
      ->check(kFinite);
  cmd->add_option("--to-ref", a->to_ref, "reference r_j, comma separated (with --from-ref)")->delimiter(',')->check(kFinite);
  cmd->add_option("--json", a->json, "write the verdict and its explanation as JSON to FILE ('-': stdout)");
  a->analysis.add(cmd);
  return {cmd, [a] { return run_explain(*a); }};
}

}  // namespace switchyard::cli
