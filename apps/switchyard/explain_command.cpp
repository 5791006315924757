// switchyard explain: one pair's verdict and the inequality that decided it, in words (and as
// JSON): with both references given (reach::consistent_switch) or over R^ij (analyse_pair).

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

using json = nlohmann::ordered_json;

struct ExplainArgs {
  std::string library, from, to;
  std::vector<double> from_ref, to_ref;
  std::optional<std::string> json;
  AnalysisFlags analysis;
};

std::string refs6(const std::vector<double>& lo, const std::vector<double>& hi) {
  std::vector<std::string> parts;
  for (std::size_t l = 0; l < lo.size(); ++l)
    parts.push_back(lo[l] == hi[l] ? fmt::format("{:.6g}", lo[l]) : fmt::format("[{:.6g}, {:.6g}]", lo[l], hi[l]));
  return fmt::format("({})", fmt::join(parts, ", "));
}

const char* set_words(sr::DecidingSet s) {
  switch (s) {
    case sr::DecidingSet::S_from: return "S_from, the initial set S_i(r_i)";
    case sr::DecidingSet::S_to: return "S_to, the target S_j(r_j)";
    case sr::DecidingSet::X_from: return "X_from, the constraints X_i";
    case sr::DecidingSet::R: return "R, the reference sets (R^ij over R_i x R_j)";
    case sr::DecidingSet::W: return "W, the disturbance (the tube converged to its limit set)";
    case sr::DecidingSet::Horizon: return "horizon (the tube or the pair horizon ended first)";
    case sr::DecidingSet::None: break;
  }
  return "none (no inequality was compared)";
}

const char* hint_words(sr::Hint h) {
  switch (h) {
    case sr::Hint::FinerStep: return "a finer time step (--step): X holds on the samples, only the enclosure between them fails";
    case sr::Hint::LongerHorizon: return "a longer horizon (--horizon, --pair-horizon): the tube was still shrinking";
    case sr::Hint::TighterBallCover: return "a tighter cover of the ball(s) of S_i: with the ball itself the inequality holds";
    case sr::Hint::SplitStates: return "splitting the states of S_i: all of S_i fails this inequality in the approximation";
    case sr::Hint::None: break;
  }
  return "";
}

void print_explanation(const Out& out, const sg::ModeLibrary& lib, const sr::Explanation& e) {
  out("  deciding set: {}\n", set_words(e.set));
  if (!e.inequality.empty()) {
    out("  inequality:   {}", e.inequality);
    if (e.coordinate >= 0) out(" (coordinate {} = {})", e.coordinate, lib.states[static_cast<std::size_t>(e.coordinate)]);
    if (e.face >= 0) out(" (row {})", e.face);
    out("\n");
  }
  if (!e.from_ref_lower.empty() || !e.to_ref_lower.empty())
    out("  references:   r_i = {}, r_j = {}\n", refs6(e.from_ref_lower, e.from_ref_upper), refs6(e.to_ref_lower, e.to_ref_upper));
  if (std::isinf(e.time_lower))
    out("  time:         forever (the equilibrium's trajectory with w = 0)\n");
  else if (!std::isnan(e.time_lower))
    out("  time:         {}\n", e.time_lower == e.time_upper ? fmt::format("t = {:.6g} s", e.time_lower)
                                                            : fmt::format("[{:.6g}, {:.6g}] s", e.time_lower, e.time_upper));
  if (!std::isnan(e.margin))
    out("  margin:       {:.6g} ({})\n", e.margin,
        e.margin >= 0 ? "the inequality holds with this much room" : "the inequality fails by this much");
  if (!std::isnan(e.cover_loss)) out("  cover loss:   {:.6g} (what the cover of S_i's ball costs in this direction)\n", e.cover_loss);
  if (e.hint != sr::Hint::None) out("  would decide: {}\n", hint_words(e.hint));
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v(i)) ? json(v(i)) : json(nullptr));
  return a;
}

json box(const std::optional<Box>& b) {
  if (!b) return nullptr;
  return {{"lower", vec(b->lower())}, {"upper", vec(b->upper())}, {"boundary", b->boundary() == Boundary::Open ? "open" : "closed"}};
}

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
  json j_out;
  j_out["from"] = mi.name;
  j_out["to"] = mj.name;
  sr::Explanation e;
  if (ri) {
    sr::ConsistencyResult r;
    try {
      r = sr::consistent_switch(mi, mj, *ri, *rj, tube, {o.pair.horizon});
    } catch (const std::invalid_argument& ex) {
      throw ExitWith{kBadReference, ex.what()};
    }
    out("({}, {}) at r_{} = {}, r_{} = {}: {}\n", mi.name, mj.name, mi.name, g6(*ri), mj.name,
        g6(*rj), sr::to_string(r.verdict));
    if (r.verdict == sr::Consistency::Consistent)
      out("  entry time:   [{:.6g}, {:.6g}] s\n", r.entry_lower, r.entry_upper);
    out("  reason:       {}\n", r.reason);
    e = r.explanation;
    j_out["from_ref"] = vec(*ri);
    j_out["to_ref"] = vec(*rj);
    j_out["verdict"] = sr::to_string(r.verdict);
    j_out["entry_time"] = r.verdict == sr::Consistency::Consistent ? json{r.entry_lower, r.entry_upper} : json(nullptr);
    j_out["reason"] = r.reason;
    j_out["witness"] = r.witness ? vec(*r.witness) : json(nullptr);
  } else {
    const sr::PairAnalysis pa = sr::analyse_pair(mi, mj, tube, o.pair);
    out("({}, {}) over R_{} x R_{}: {}, R^ij {}\n", mi.name, mj.name, mi.name, mj.name, sr::to_string(pa.verdict),
        sr::to_string(pa.shape));
    if (pa.from_refs && pa.to_refs)
      out("  R^ij:         {} x {}, entry time [{:.6g}, {:.6g}] s\n", g6(*pa.from_refs), g6(*pa.to_refs),
          pa.entry_lower, pa.entry_upper);
    out("  reason:       {}\n", pa.reason);
    e = pa.explanation;
    j_out["verdict"] = sr::to_string(pa.verdict);
    j_out["shape"] = sr::to_string(pa.shape);
    j_out["from_refs"] = box(pa.from_refs);
    j_out["to_refs"] = box(pa.to_refs);
    j_out["entry_time"] = pa.from_refs ? json{pa.entry_lower, pa.entry_upper} : json(nullptr);
    j_out["reason"] = pa.reason;
    j_out["witness"] = pa.witness ? vec(*pa.witness) : json(nullptr);
  }
  print_explanation(out, lib, e);
  j_out["explanation"] = json::parse(sg::explanation_json(e));
  Outputs::write(json_out, json_out != nullptr ? j_out.dump(2) + "\n" : std::string());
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
