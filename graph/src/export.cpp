#include <switchyard/graph/export.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace switchyard::graph {

namespace {

using json = nlohmann::ordered_json;

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isfinite(v(i))) {
      a.push_back(v(i));
    } else {
      a.push_back(nullptr);
    }
  }
  return a;
}

json box(const Box& b) {
  return {{"lower", vec(b.lower())}, {"upper", vec(b.upper())}, {"boundary", b.boundary() == Boundary::Open ? "open" : "closed"}};
}

const char* kind(RejectionKind k) {
  switch (k) {
    case RejectionKind::NotConsistent: return "not-consistent";
    case RejectionKind::NotProduct: return "not-product";
    default: return "unknown";
  }
}

std::string dot_id(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

namespace {

// Appends `text` (a value's dump(2)) with every line after the first indented by `pad` more
// spaces: nested at that depth, it reads exactly as dump(2) of the enclosing document would.
void append_indented(std::string& out, const std::string& text, std::size_t pad) {
  for (char c : text) {
    out += c;
    if (c == '\n') out.append(pad, ' ');
  }
}

// `"key": [ ... ]` as dump(2) writes it at depth 1, one element at a time (element(i) is built,
// dumped and dropped), so that no document of the whole graph is held in memory: at N = 1000
// the links alone are 7 million objects.
template <class Element>
void append_array(std::string& out, const char* key, std::size_t count, Element&& element, bool last) {
  out += fmt::format("  \"{}\": ", key);
  if (count == 0) {
    out += "[]";
  } else {
    out += "[\n";
    for (std::size_t i = 0; i < count; ++i) {
      out += "    ";
      append_indented(out, element(i).dump(2), 4);
      out += i + 1 < count ? ",\n" : "\n";
    }
    out += "  ]";
  }
  out += last ? "\n" : ",\n";
}

}  // namespace

std::string graph_json(const ConsistentGraph& g) {
  std::string out = "{\n";
  append_array(out, "modes", g.modes.size(), [&](std::size_t i) { return json(g.modes[i]); }, false);
  append_array(
      out, "transitions", g.transitions.size(),
      [&](std::size_t t) {
        const Transition& x = g.transitions[t];
        return json{{"from", g.modes[x.from]},
                    {"to", g.modes[x.to]},
                    {"from_refs", box(x.from_refs)},
                    {"to_refs", box(x.to_refs)},
                    {"entry_time", {x.entry_lower, x.entry_upper}},
                    {"origin", x.origin == Origin::Paper ? "paper" : "product-cover"},
                    {"exit_submode", g.submode_name(2 * t)},
                    {"entry_submode", g.submode_name(2 * t + 1)},
                    {"how", x.how}};
      },
      false);
  append_array(
      out, "rejected", g.rejected.size(),
      [&](std::size_t i) {
        const Rejection& r = g.rejected[i];
        json e = {{"from", g.modes[r.from]}, {"to", g.modes[r.to]}, {"kind", kind(r.kind)}, {"reason", r.reason}};
        if (r.witness) e["witness"] = vec(*r.witness);
        return e;
      },
      false);
  append_array(
      out, "submodes", g.submode_count(),
      [&](std::size_t s) {
        const Transition& x = g.transitions[s / 2];
        return json{{"name", g.submode_name(s)},
                    {"mode", g.modes[g.submode_mode(s)]},
                    {"from", g.modes[x.from]},
                    {"to", g.modes[x.to]},
                    {"role", s % 2 == 0 ? "exit" : "entry"}};
      },
      false);
  // Links in CSR order: link k belongs to the transition a with link_offsets[a] <= k < [a + 1].
  std::size_t a = 0;
  append_array(
      out, "links", g.link_count(),
      [&](std::size_t k) {
        while (g.link_offsets[a + 1] <= k) ++a;
        return json{{"from", g.submode_name(2 * a + 1)}, {"to", g.submode_name(2 * std::size_t{g.link_targets[k]})}};
      },
      false);
  const json summary = {{"modes", g.modes.size()},
                        {"transitions", g.transitions.size()},
                        {"rejected", g.rejected.size()},
                        {"submodes", g.submode_count()},
                        {"links", g.link_count()},
                        {"edge_density", g.edge_density()}};
  out += "  \"summary\": ";
  append_indented(out, summary.dump(2), 2);
  out += "\n}\n";
  return out;
}

std::string plan_json(const ConsistentGraph& g, const PlanRequest& req, const PlanResult& res) {
  json j;
  j["task"] = {{"from", g.modes.at(req.from)}, {"to", g.modes.at(req.to)}};
  if (req.from_ref) j["task"]["from_ref"] = vec(*req.from_ref);
  if (req.to_ref) j["task"]["to_ref"] = vec(*req.to_ref);
  j["cost"] = req.cost == Cost::Switches ? "switches" : "time";
  j["found"] = res.status == PlanStatus::Found;
  if (res.status != PlanStatus::Found) {
    j["status"] = res.status == PlanStatus::NoPath ? "no-path" : "bad-reference";
    j["reason"] = res.message;
    json b = json::array();
    for (const Blocker& x : res.blocking) b.push_back({{"from", g.modes[x.from]}, {"to", g.modes[x.to]}, {"reason", x.reason}});
    j["blocking"] = std::move(b);
    return j.dump(2) + "\n";
  }
  const Plan& p = *res.plan;
  json seq = json::array(), refs = json::array(), subs = json::array(), sw = json::array();
  for (const PlanStep& s : p.steps) {
    seq.push_back(g.modes[s.mode]);
    refs.push_back({{"mode", g.modes[s.mode]}, {"r", vec(s.reference)}, {"allowed", box(s.allowed)}});
  }
  for (std::size_t s : p.submodes) subs.push_back(g.submode_name(s));
  for (const PlanSwitch& s : p.switches) {
    sw.push_back({{"from", g.modes[s.from]},
                  {"to", g.modes[s.to]},
                  {"condition", s.condition},
                  {"entry_time", {s.entry_lower, s.entry_upper}}});
  }
  j["sequence"] = std::move(seq);
  j["submodes"] = std::move(subs);
  j["references"] = std::move(refs);
  j["switches"] = std::move(sw);
  j["time_bound"] = p.time_bound;
  return j.dump(2) + "\n";
}

std::string graph_dot(const ConsistentGraph& g) {
  std::string out = "digraph consistent_mode_graph {\n  compound=true;\n  rankdir=LR;\n  node [shape=ellipse, fontsize=10];\n";
  std::vector<std::vector<std::size_t>> by_mode(g.modes.size());
  for (std::size_t s = 0; s < g.submode_count(); ++s) by_mode[g.submode_mode(s)].push_back(s);
  for (std::size_t m = 0; m < g.modes.size(); ++m) {
    out += fmt::format("  subgraph {} {{\n    label={};\n    style=rounded;\n", dot_id("cluster_" + g.modes[m]), dot_id(g.modes[m]));
    if (by_mode[m].empty()) {
      out += fmt::format("    {} [label={}, shape=box, style=dashed, color=grey];\n", dot_id("mode:" + g.modes[m]), dot_id(g.modes[m]));
    }
    for (std::size_t s : by_mode[m]) out += fmt::format("    {};\n", dot_id(g.submode_name(s)));
    out += "  }\n";
  }
  for (std::size_t t = 0; t < g.transitions.size(); ++t) {
    out += fmt::format("  {} -> {} [label={}{}];\n", dot_id(g.submode_name(2 * t)), dot_id(g.submode_name(2 * t + 1)),
                       dot_id(fmt::format("t*={:.3g}", g.transitions[t].entry_upper)),
                       g.transitions[t].origin == Origin::ProductCover ? ", color=orange" : "");
    for (std::uint64_t k = g.link_offsets[t]; k < g.link_offsets[t + 1]; ++k) {
      out += fmt::format("  {} -> {} [style=dashed];\n", dot_id(g.submode_name(2 * t + 1)),
                         dot_id(g.submode_name(2 * std::size_t{g.link_targets[k]})));
    }
  }
  out += "}\n";
  return out;
}

}  // namespace switchyard::graph
