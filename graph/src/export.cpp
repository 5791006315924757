#include <switchyard/graph/export.hpp>

#include "assumption1_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <span>
#include <string_view>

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

// graph_json writes the text that dump(2) of the whole document would give, but directly: at
// N = 500 the file is ~360 MB (1.35 million links), and building, dumping and re-indenting one
// nlohmann object per element takes seconds. nlohmann still produces every string and number
// (escaping, its shortest round-trip doubles, its error on invalid UTF-8), so the bytes cannot
// drift from its formatting; only the fixed layout of dump(2) is spelled out here.
//
// Layout of dump(2) for this document: top-level keys at 2 spaces, elements of their arrays at 4,
// the members of an element object at 6, and each deeper level 2 more.

// Appends a string as dump() writes it: quoted and escaped. dump() copies printable ASCII other
// than '"' and '\\' unchanged (it escapes only those two, control characters and, with
// ensure_ascii, non-ASCII), so such strings, the long generated reasons among them, skip the
// serializer; any other string goes through nlohmann, which also rejects invalid UTF-8 as
// dump() of the whole document would.
void append_quoted(std::string& out, std::string_view s) {
  const bool plain = std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c <= 0x7e && c != '"' && c != '\\'; });
  if (plain) {
    out += '"';
    out += s;
    out += '"';
  } else {
    out += json(std::string(s)).dump();
  }
}

std::string quoted(const std::string& s) {
  std::string out;
  append_quoted(out, s);
  return out;
}

// A number as dump() writes it; vec() stores non-finite values as null, and dump() writes a
// non-finite double as null too, so both paths agree. The digits are nlohmann's own (the Grisu2 shortest round-trip form its serializer writes for a
// double, detail::to_chars), without building a json value per number.
void append_number(std::string& out, double x) {
  if (std::isfinite(x)) {
    std::array<char, 64> buffer{};
    const char* end = nlohmann::detail::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
    out.append(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
  } else {
    out += "null";
  }
}

// An integer as dump() writes it (plain decimal).
void append_integer(std::string& out, long long x) {
  std::array<char, 24> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  out.append(buffer.data(), r.ptr);
}

// An array of numbers as dump(2) writes it when its key is indented by `indent` spaces.
void append_numbers(std::string& out, std::span<const double> v, std::size_t indent) {
  if (v.empty()) {
    out += "[]";
    return;
  }
  out += "[\n";
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.append(indent + 2, ' ');
    append_number(out, v[i]);
    out += i + 1 < v.size() ? ",\n" : "\n";
  }
  out.append(indent, ' ');
  out += ']';
}

std::span<const double> values(const Eigen::VectorXd& v) { return {v.data(), static_cast<std::size_t>(v.size())}; }

// box() as dump(2) writes it when its key is indented by `indent` spaces.
void append_box(std::string& out, const Box& b, std::size_t indent) {
  const std::string pad(indent + 2, ' ');
  out += "{\n";
  out += pad;
  out += "\"lower\": ";
  append_numbers(out, values(b.lower()), indent + 2);
  out += ",\n";
  out += pad;
  out += "\"upper\": ";
  append_numbers(out, values(b.upper()), indent + 2);
  out += ",\n";
  out += pad;
  out += b.boundary() == Boundary::Open ? "\"boundary\": \"open\"\n" : "\"boundary\": \"closed\"\n";
  out.append(indent, ' ');
  out += '}';
}

// The members of an object as dump(2) writes them when the object's key is indented by `indent`
// spaces: "{", one member per line at indent + 2, "}" at indent. Every object written with it has
// at least one member, so the empty form "{}" is never needed.
class Members {
 public:
  Members(std::string& out, std::size_t indent) : out_(out), indent_(indent) { out_ += '{'; }
  // Starts member `key` (a fixed ASCII name that needs no escaping); the caller appends the value.
  std::string& key(std::string_view key) {
    out_ += first_ ? "\n" : ",\n";
    first_ = false;
    out_.append(indent_ + 2, ' ');
    out_ += '"';
    out_ += key;
    out_ += "\": ";
    return out_;
  }
  void end() {
    out_ += '\n';
    out_.append(indent_, ' ');
    out_ += '}';
  }
  std::size_t inner() const { return indent_ + 2; }

 private:
  std::string& out_;
  std::size_t indent_;
  bool first_ = true;
};

void append_number_or_null(std::string& out, bool present, double x) {
  if (present) {
    append_number(out, x);
  } else {
    out += "null";
  }
}

// A reference pair of an explanation: null when both bounds are empty, else {"lower", "upper"}.
void append_refs(std::string& out, const std::vector<double>& lo, const std::vector<double>& hi, std::size_t indent) {
  if (lo.empty() && hi.empty()) {
    out += "null";
    return;
  }
  Members m(out, indent);
  append_numbers(m.key("lower"), lo, m.inner());
  append_numbers(m.key("upper"), hi, m.inner());
  m.end();
}

// The "explanation" object (docs/graph.md, "Explanations") as dump(2) writes it when its key is
// indented by `indent` spaces.
void append_explanation(std::string& out, const reach::Explanation& e, std::size_t indent) {
  Members m(out, indent);
  append_quoted(m.key("set"), reach::to_string(e.set));
  append_quoted(m.key("inequality"), e.inequality);
  if (e.coordinate >= 0) {
    append_integer(m.key("coordinate"), e.coordinate);
  } else {
    m.key("coordinate") += "null";
  }
  if (e.face >= 0) {
    append_integer(m.key("face"), e.face);
  } else {
    m.key("face") += "null";
  }
  append_refs(m.key("from_ref"), e.from_ref_lower, e.from_ref_upper, m.inner());
  append_refs(m.key("to_ref"), e.to_ref_lower, e.to_ref_upper, m.inner());
  const bool forever = std::isinf(e.time_lower);
  if (std::isnan(e.time_lower) || forever) {
    m.key("time") += "null";
  } else {
    const double time[] = {e.time_lower, e.time_upper};
    append_numbers(m.key("time"), time, m.inner());
  }
  m.key("forever") += forever ? "true" : "false";
  append_number_or_null(m.key("margin"), std::isfinite(e.margin), e.margin);
  append_number_or_null(m.key("cover_loss"), std::isfinite(e.cover_loss), e.cover_loss);
  append_quoted(m.key("hint"), reach::to_string(e.hint));
  m.end();
}

// One object element of a top-level array, laid out as dump(2) does at that depth: "{" at 4
// spaces, one member per line at 6, "}" at 4 (written by end()). Every element has at least one
// member, so the empty form "{}" is never needed.
class Element {
 public:
  explicit Element(std::string& out) : out_(out) { out_ += "    {"; }
  void end() { out_ += "\n    }"; }

  // Starts member `key` (a fixed ASCII name that needs no escaping); the caller appends the value.
  std::string& key(std::string_view key) {
    out_ += first_ ? "\n      \"" : ",\n      \"";
    first_ = false;
    out_ += key;
    out_ += "\": ";
    return out_;
  }
  // Member `key` whose value is already JSON text (a quoted string or a literal).
  void add(std::string_view key, std::string_view value) { this->key(key) += value; }

 private:
  std::string& out_;
  bool first_ = true;
};

// `"key": [ ... ]` as dump(2) writes it at depth 1; element(i) appends element i at 4 spaces
// (no trailing newline).
// Where the text goes: kept in `out` (sink null), or passed to the sink whenever a few MB have
// gathered (a large graph's JSON is GBs: one string of it cost its memory and its page faults).
struct Output {
  std::string& out;
  std::ostream* sink = nullptr;
  void flush_if_large() {
    constexpr std::size_t kChunk = std::size_t{4} << 20;
    if (sink && out.size() >= kChunk) flush();
  }
  void flush() {
    if (!sink) return;
    sink->write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
};

template <class AppendElement>
void append_array(Output& o, std::string_view key, std::size_t count, AppendElement&& element) {
  std::string& out = o.out;
  out += "  \"";
  out += key;
  out += "\": ";
  if (count == 0) {
    out += "[]";
  } else {
    out += "[\n";
    for (std::size_t i = 0; i < count; ++i) {
      element(i);
      out += i + 1 < count ? ",\n" : "\n";
      o.flush_if_large();
    }
    out += "  ]";
  }
  out += ",\n";  // "summary" always follows
}

// Appends `text` (a value's dump(2)) with every line after the first indented by `pad` more
// spaces: nested at that depth, it reads exactly as dump(2) of the enclosing document would.
void append_indented(std::string& out, const std::string& text, std::size_t pad) {
  for (char c : text) {
    out += c;
    if (c == '\n') out.append(pad, ' ');
  }
}

// About the output size (a little more, unless many characters need escapes), so that the string
// is allocated once instead of being copied each time it doubles (hundreds of MB at N = 500).
std::size_t estimated_size(const ConsistentGraph& g, const std::vector<std::string>& mode_q,
                           const std::vector<std::string>& submode_q) {
  // Per element: the fixed text of its keys and layout; kNumber covers one number with its line.
  constexpr std::size_t kNumber = 40;
  constexpr std::size_t kExplanation = 600;  // the "explanation" object with a 1-D reference pair
  const auto dim = [](const Eigen::VectorXd& v) { return static_cast<std::size_t>(v.size()); };
  std::size_t n = 1024;
  for (const std::string& m : mode_q) n += 8 + m.size();
  for (std::size_t t = 0; t < g.transitions.size(); ++t) {
    const Transition& x = g.transitions[t];
    n += 400 + mode_q[x.from].size() + mode_q[x.to].size() + submode_q[2 * t].size() + submode_q[2 * t + 1].size() +
         x.how.size() + kNumber * (2 + 2 * dim(x.from_refs.lower()) + 2 * dim(x.to_refs.lower())) +
         kExplanation + x.explanation.inequality.size();
  }
  for (const Rejection& r : g.rejected) {
    n += 120 + kExplanation + r.explanation.inequality.size() + mode_q[r.from].size() + mode_q[r.to].size() + r.reason.size() +
         (r.witness ? 20 + kNumber * dim(*r.witness) : 0);
  }
  for (std::size_t s = 0; s < g.submode_count(); ++s) {
    const Transition& x = g.transitions[s / 2];
    n += 120 + submode_q[s].size() + mode_q[g.submode_mode(s)].size() + mode_q[x.from].size() + mode_q[x.to].size();
  }
  std::size_t a = 0;
  for (std::size_t k = 0; k < g.link_count(); ++k) {
    while (g.link_offsets[a + 1] <= k) ++a;
    n += 48 + submode_q[2 * a + 1].size() + submode_q[2 * std::size_t{g.link_targets[k]}].size();
  }
  return n;
}

}  // namespace

namespace {
void emit_graph_json(const ConsistentGraph& g, std::string& out, std::ostream* sink) {
  // Every name is escaped once: a submode name appears in up to thousands of links.
  std::vector<std::string> mode_q, submode_q;
  mode_q.reserve(g.modes.size());
  for (const std::string& m : g.modes) mode_q.push_back(quoted(m));
  submode_q.reserve(g.submode_count());
  for (std::size_t s = 0; s < g.submode_count(); ++s) submode_q.push_back(quoted(g.submode_name(s)));

  Output o{out, sink};
  out.reserve(sink ? (std::size_t{5} << 20) : estimated_size(g, mode_q, submode_q));
  out += "{\n";
  append_array(o, "modes", g.modes.size(), [&](std::size_t i) {
    out += "    ";
    append_indented(out, detail::mode_entry_json(g.modes[i], i < g.assumption1.size() ? &g.assumption1[i] : nullptr).dump(2), 4);
  });
  append_array(o, "transitions", g.transitions.size(), [&](std::size_t t) {
    const Transition& x = g.transitions[t];
    Element e(out);
    e.add("from", mode_q[x.from]);
    e.add("to", mode_q[x.to]);
    append_box(e.key("from_refs"), x.from_refs, 6);
    append_box(e.key("to_refs"), x.to_refs, 6);
    const double entry_time[] = {x.entry_lower, x.entry_upper};
    append_numbers(e.key("entry_time"), entry_time, 6);
    append_quoted(e.key("origin"), to_string(x.origin));
    e.add("exit_submode", submode_q[2 * t]);
    e.add("entry_submode", submode_q[2 * t + 1]);
    append_quoted(e.key("how"), x.how);
    append_explanation(e.key("explanation"), x.explanation, 6);
    e.end();
  });
  append_array(o, "rejected", g.rejected.size(), [&](std::size_t i) {
    const Rejection& r = g.rejected[i];
    Element e(out);
    e.add("from", mode_q[r.from]);
    e.add("to", mode_q[r.to]);
    append_quoted(e.key("kind"), to_string(r.kind));
    append_quoted(e.key("reason"), r.reason);
    if (r.witness) append_numbers(e.key("witness"), values(*r.witness), 6);
    append_explanation(e.key("explanation"), r.explanation, 6);
    e.end();
  });
  append_array(o, "submodes", g.submode_count(), [&](std::size_t s) {
    const Transition& x = g.transitions[s / 2];
    Element e(out);
    e.add("name", submode_q[s]);
    e.add("mode", mode_q[g.submode_mode(s)]);
    e.add("from", mode_q[x.from]);
    e.add("to", mode_q[x.to]);
    e.add("role", s % 2 == 0 ? "\"exit\"" : "\"entry\"");
    e.end();
  });
  // Links in CSR order: link k belongs to the transition a with link_offsets[a] <= k < [a + 1].
  std::size_t a = 0;
  append_array(o, "links", g.link_count(), [&](std::size_t k) {
    while (g.link_offsets[a + 1] <= k) ++a;
    Element e(out);
    e.add("from", submode_q[2 * a + 1]);
    e.add("to", submode_q[2 * std::size_t{g.link_targets[k]}]);
    e.end();
  });
  const json summary = {{"modes", g.modes.size()},
                        {"transitions", g.transitions.size()},
                        {"rejected", g.rejected.size()},
                        {"submodes", g.submode_count()},
                        {"links", g.link_count()},
                        {"edge_density", g.edge_density()}};
  out += "  \"summary\": ";
  append_indented(out, summary.dump(2), 2);
  out += "\n}\n";
  o.flush();
}
}  // namespace

std::string explanation_json(const reach::Explanation& e) {
  std::string out;
  append_explanation(out, e, 0);
  return out;
}

std::string graph_json(const ConsistentGraph& g) {
  std::string out;
  emit_graph_json(g, out, nullptr);
  return out;
}

void write_graph_json(const ConsistentGraph& g, std::ostream& os) {
  std::string buffer;
  emit_graph_json(g, buffer, &os);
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
