// One pair explained: the verdict from reach (consistent_switch at a reference pair, analyse_pair
// over R^ij) and its reach::Explanation, in words and as JSON.
#include <switchyard/graph/explain_pair.hpp>

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <switchyard/graph/export.hpp>

namespace switchyard::graph {

namespace {

using json = nlohmann::ordered_json;

std::string refs6(const std::vector<double>& lo, const std::vector<double>& hi) {
  std::vector<std::string> parts;
  for (std::size_t l = 0; l < lo.size(); ++l)
    parts.push_back(lo[l] == hi[l] ? fmt::format("{:.6g}", lo[l]) : fmt::format("[{:.6g}, {:.6g}]", lo[l], hi[l]));
  return fmt::format("({})", fmt::join(parts, ", "));
}

const char* set_words(reach::DecidingSet s) {
  switch (s) {
    case reach::DecidingSet::S_from: return "S_from, the initial set S_i(r_i)";
    case reach::DecidingSet::S_to: return "S_to, the target S_j(r_j)";
    case reach::DecidingSet::X_from: return "X_from, the constraints X_i";
    case reach::DecidingSet::R: return "R, the reference sets (R^ij over R_i x R_j)";
    case reach::DecidingSet::W: return "W, the disturbance (the tube converged to its limit set)";
    case reach::DecidingSet::Horizon: return "horizon (the tube or the pair horizon ended first)";
    case reach::DecidingSet::None: break;
  }
  return "none (no inequality was compared)";
}

const char* hint_words(reach::Hint h) {
  switch (h) {
    case reach::Hint::FinerStep: return "a finer time step (--step): X holds on the samples, only the enclosure between them fails";
    case reach::Hint::LongerHorizon: return "a longer horizon (--horizon, --pair-horizon): the tube was still shrinking";
    case reach::Hint::TighterBallCover: return "a tighter cover of the ball(s) of S_i: with the ball itself the inequality holds";
    case reach::Hint::SplitStates: return "splitting the states of S_i: all of S_i fails this inequality in the approximation";
    case reach::Hint::None: break;
  }
  return "";
}

void append_explanation(std::string& s, const ModeLibrary& lib, const reach::Explanation& e) {
  auto out = std::back_inserter(s);
  fmt::format_to(out, "  deciding set: {}\n", set_words(e.set));
  if (!e.inequality.empty()) {
    fmt::format_to(out, "  inequality:   {}", e.inequality);
    if (e.coordinate >= 0) fmt::format_to(out, " (coordinate {} = {})", e.coordinate, lib.states[static_cast<std::size_t>(e.coordinate)]);
    if (e.face >= 0) fmt::format_to(out, " (row {})", e.face);
    s += "\n";
  }
  if (!e.from_ref_lower.empty() || !e.to_ref_lower.empty())
    fmt::format_to(out, "  references:   r_i = {}, r_j = {}\n", refs6(e.from_ref_lower, e.from_ref_upper), refs6(e.to_ref_lower, e.to_ref_upper));
  if (std::isinf(e.time_lower))
    s += "  time:         forever (the equilibrium's trajectory with w = 0)\n";
  else if (!std::isnan(e.time_lower))
    fmt::format_to(out, "  time:         {}\n",
                   e.time_lower == e.time_upper ? fmt::format("t = {:.6g} s", e.time_lower) : fmt::format("[{:.6g}, {:.6g}] s", e.time_lower, e.time_upper));
  if (!std::isnan(e.margin))
    fmt::format_to(out, "  margin:       {:.6g} ({})\n", e.margin,
                   e.margin >= 0 ? "the inequality holds with this much room" : "the inequality fails by this much");
  if (!std::isnan(e.cover_loss)) fmt::format_to(out, "  cover loss:   {:.6g} (what the cover of S_i's ball costs in this direction)\n", e.cover_loss);
  if (e.hint != reach::Hint::None) fmt::format_to(out, "  would decide: {}\n", hint_words(e.hint));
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

}  // namespace

std::string format_vector_g6(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{:.6g}", i ? ", " : "", v(i));
  return s + "]";
}

std::string format_box_g6(const Box& b) {
  const bool o = b.boundary() == Boundary::Open;
  std::string s;
  for (Eigen::Index i = 0; i < b.dim(); ++i)
    s += fmt::format("{}{}{:.6g}, {:.6g}{}", i ? " x " : "", o ? "(" : "[", b.lower()(i), b.upper()(i), o ? ")" : "]");
  return s;
}

const reach::Explanation& ExplainedPair::explanation() const {
  if (const auto* r = std::get_if<reach::ConsistencyResult>(&result)) return r->explanation;
  return std::get<reach::PairAnalysis>(result).explanation;
}

ExplainedPair explain_pair(const ModeLibrary& lib, std::uint32_t from, std::uint32_t to, const std::optional<Eigen::VectorXd>& from_ref,
                           const std::optional<Eigen::VectorXd>& to_ref, const reach::ModeTube& tube, const BuildOptions& options) {
  if (from >= lib.modes.size() || to >= lib.modes.size()) throw std::invalid_argument("explain: mode index out of range");
  if (from_ref.has_value() != to_ref.has_value())
    throw std::invalid_argument("explain: give both references (one reference pair) or neither (all of R^ij)");
  const reach::SetpointMode& mi = lib.modes[from];
  const reach::SetpointMode& mj = lib.modes[to];
  for (auto [r, m, what] : {std::tuple{&from_ref, &mi, "from_ref"}, std::tuple{&to_ref, &mj, "to_ref"}})
    if (*r && (*r)->size() != m->reference_dim())
      throw std::invalid_argument(fmt::format("{}: mode {} has {} reference components, {} given", what, m->name, m->reference_dim(), (*r)->size()));
  ExplainedPair e{from, to, from_ref, to_ref, reach::ConsistencyResult{}};
  if (from_ref)
    e.result = reach::consistent_switch(mi, mj, *from_ref, *to_ref, tube, {options.pair.horizon});
  else
    e.result = reach::analyse_pair(mi, mj, tube, options.pair);
  return e;
}

std::string explained_pair_text(const ModeLibrary& lib, const ExplainedPair& e) {
  const reach::SetpointMode& mi = lib.modes[e.from];
  const reach::SetpointMode& mj = lib.modes[e.to];
  std::string s;
  auto out = std::back_inserter(s);
  if (const auto* r = std::get_if<reach::ConsistencyResult>(&e.result)) {
    fmt::format_to(out, "({}, {}) at r_{} = {}, r_{} = {}: {}\n", mi.name, mj.name, mi.name, format_vector_g6(*e.from_ref), mj.name,
                   format_vector_g6(*e.to_ref), reach::to_string(r->verdict));
    if (r->verdict == reach::Consistency::Consistent) fmt::format_to(out, "  entry time:   [{:.6g}, {:.6g}] s\n", r->entry_lower, r->entry_upper);
    fmt::format_to(out, "  reason:       {}\n", r->reason);
  } else {
    const auto& pa = std::get<reach::PairAnalysis>(e.result);
    fmt::format_to(out, "({}, {}) over R_{} x R_{}: {}, R^ij {}\n", mi.name, mj.name, mi.name, mj.name, reach::to_string(pa.verdict),
                   reach::to_string(pa.shape));
    if (pa.from_refs && pa.to_refs)
      fmt::format_to(out, "  R^ij:         {} x {}, entry time [{:.6g}, {:.6g}] s\n", format_box_g6(*pa.from_refs), format_box_g6(*pa.to_refs),
                     pa.entry_lower, pa.entry_upper);
    fmt::format_to(out, "  reason:       {}\n", pa.reason);
  }
  append_explanation(s, lib, e.explanation());
  return s;
}

std::string explained_pair_json(const ModeLibrary& lib, const ExplainedPair& e) {
  json j;
  j["from"] = lib.modes[e.from].name;
  j["to"] = lib.modes[e.to].name;
  if (const auto* r = std::get_if<reach::ConsistencyResult>(&e.result)) {
    j["from_ref"] = vec(*e.from_ref);
    j["to_ref"] = vec(*e.to_ref);
    j["verdict"] = reach::to_string(r->verdict);
    j["entry_time"] = r->verdict == reach::Consistency::Consistent ? json{r->entry_lower, r->entry_upper} : json(nullptr);
    j["reason"] = r->reason;
    j["witness"] = r->witness ? vec(*r->witness) : json(nullptr);
  } else {
    const auto& pa = std::get<reach::PairAnalysis>(e.result);
    j["verdict"] = reach::to_string(pa.verdict);
    j["shape"] = reach::to_string(pa.shape);
    j["from_refs"] = box(pa.from_refs);
    j["to_refs"] = box(pa.to_refs);
    j["entry_time"] = pa.from_refs ? json{pa.entry_lower, pa.entry_upper} : json(nullptr);
    j["reason"] = pa.reason;
    j["witness"] = pa.witness ? vec(*pa.witness) : json(nullptr);
  }
  j["explanation"] = json::parse(explanation_json(e.explanation()));
  return j.dump(2) + "\n";
}

}  // namespace switchyard::graph
