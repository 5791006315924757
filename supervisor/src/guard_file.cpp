#include <switchyard/supervisor/guard_file.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace switchyard::supervisor {

std::string hex_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const bool neg = std::signbit(v);
  const auto res = std::to_chars(buf, buf + sizeof buf, std::fabs(v), std::chars_format::hex);
  std::string out = neg ? "-0x" : "0x";
  out.append(buf, res.ptr);
  return out;
}

namespace {

// --- writing ---------------------------------------------------------------------------------
std::string idx(std::uint32_t i) { return i == kNone ? "-" : std::to_string(i); }

template <class T, class F>
void section(std::string& out, const char* name, const std::vector<T>& v, F&& record) {
  out += name;
  out += ' ';
  out += std::to_string(v.size());
  out += '\n';
  for (const T& x : v) {
    record(x);
    out += '\n';
  }
}

// --- reading ---------------------------------------------------------------------------------
class Reader {
 public:
  Reader(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected) const {
    throw std::invalid_argument(std::string(source_) + ":" + std::to_string(tok_line_) + ":" + std::to_string(tok_col_) +
                                ": " + field + ": expected " + expected);
  }
  /// The next whitespace-separated token on the current line ("" at the end of the line).
  std::string_view token() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
    tok_line_ = line_;
    tok_col_ = static_cast<long>(pos_ - line_start_) + 1;
    const std::size_t b = pos_;
    while (pos_ < text_.size() && text_[pos_] != ' ' && text_[pos_] != '\t' && text_[pos_] != '\r' && text_[pos_] != '\n')
      ++pos_;
    return text_.substr(b, pos_ - b);
  }
  /// Ends the current record: nothing but blanks up to the end of the line.
  void end_line(const std::string& field) {
    if (!token().empty()) fail(field, "the end of the line");
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
      line_start_ = pos_;
    }
  }
  std::uint32_t index(const std::string& field, bool allow_none = false) {
    const std::string_view t = token();
    if (allow_none && t == "-") return kNone;
    std::uint32_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v == kNone)
      fail(field, allow_none ? "a non-negative integer or '-'" : "a non-negative integer");
    return v;
  }
  std::uint8_t flag(const std::string& field) {
    const std::string_view t = token();
    if (t != "0" && t != "1") fail(field, "0 or 1");
    return t == "1" ? 1 : 0;
  }
  double number(const std::string& field) {
    std::string_view t = token();
    bool neg = false;
    if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
      neg = t[0] == '-';
      t.remove_prefix(1);
    }
    double v = 0;
    if (t == "inf") {
      v = HUGE_VAL;
    } else if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
      t.remove_prefix(2);
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::hex);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size()) fail(field, "a hexadecimal float such as 0x1.8p+1");
    } else {
      fail(field, "a hexadecimal float such as 0x1.8p+1, or inf");
    }
    return neg ? -v : v;
  }
  std::size_t header(const char* name) {
    const std::string_view t = token();
    if (t != name) fail("section", std::string("'") + name + " COUNT'");
    const std::uint32_t n = index(name);
    // Every record takes at least two characters: a larger count cannot be honest (and must not
    // make the reader allocate for it).
    if (n > text_.size() / 2) fail(name, "a count that the rest of the file can hold");
    end_line(name);
    return n;
  }
  std::string name(const std::string& field) {
    const std::string_view t = token();
    if (t.empty()) fail(field, "a name");
    return std::string(t);
  }

 private:
  std::string_view text_, source_;
  std::size_t pos_ = 0, line_start_ = 0;
  long line_ = 1, tok_line_ = 1, tok_col_ = 1;
};

}  // namespace

std::string format_guard_file(const GuardTable& t) {
  validate(t);
  std::string out = "switchyard-guards " + std::to_string(kGuardFormatVersion) + "\n";
  out += "state_dim " + std::to_string(t.state_dim) + "\n";
  section(out, "coefficients", t.coefficients, [&](double v) { out += hex_double(v); });
  section(out, "rows", t.rows, [&](const GuardRow& r) {
    out += std::to_string(r.coef) + ' ' + std::to_string(r.ref_count) + ' ' + hex_double(r.bound) + ' ' +
           hex_double(r.ref_error) + ' ' + std::to_string(r.strict);
  });
  section(out, "regions", t.regions, [&](const GuardRegion& g) {
    out += std::to_string(g.row_begin) + ' ' + std::to_string(g.row_end) + ' ' + std::to_string(g.exact) + ' ' +
           std::to_string(g.available);
  });
  section(out, "boxes", t.boxes, [&](const GuardBox& b) {
    out += std::to_string(b.begin) + ' ' + std::to_string(b.dim) + ' ' + std::to_string(b.open);
  });
  std::vector<std::size_t> bounds(t.box_lower.size());
  for (std::size_t k = 0; k < bounds.size(); ++k) bounds[k] = k;
  section(out, "box_bounds", bounds, [&](std::size_t k) { out += hex_double(t.box_lower[k]) + ' ' + hex_double(t.box_upper[k]); });
  section(out, "ref_values", t.ref_values, [&](double v) { out += hex_double(v); });
  section(out, "modes", t.modes, [&](const GuardMode& m) {
    out += m.name + ' ' + std::to_string(m.ref_dim) + ' ' + std::to_string(m.references) + ' ' + idx(m.initial) + ' ' +
           idx(m.constraints);
  });
  section(out, "transitions", t.transitions, [&](const GuardTransition& x) {
    out += std::to_string(x.from) + ' ' + std::to_string(x.to) + ' ' + std::to_string(x.from_refs) + ' ' +
           std::to_string(x.to_refs) + ' ' + hex_double(x.entry_lower) + ' ' + hex_double(x.entry_upper) + ' ' +
           std::to_string(x.default_to_ref);
  });
  section(out, "plan_steps", t.plan_steps, [&](const GuardPlanStep& s) {
    out += std::to_string(s.mode) + ' ' + std::to_string(s.reference) + ' ' + std::to_string(s.allowed);
  });
  section(out, "plan_switches", t.plan_switches,
          [&](const GuardPlanSwitch& s) { out += hex_double(s.entry_lower) + ' ' + hex_double(s.entry_upper); });
  out += "end\n";
  return out;
}

GuardTable parse_guard_file(std::string_view text, std::string_view source_name) {
  Reader in(text, source_name);
  GuardTable t;
  if (in.token() != "switchyard-guards") in.fail("header", "'switchyard-guards VERSION' on the first line");
  const std::uint32_t version = in.index("version");
  if (version != kGuardFormatVersion) in.fail("version", std::to_string(kGuardFormatVersion) + " (this reader's format)");
  in.end_line("header");
  if (in.token() != "state_dim") in.fail("section", "'state_dim N'");
  t.state_dim = in.index("state_dim");
  in.end_line("state_dim");
  t.coefficients.resize(in.header("coefficients"));
  for (double& v : t.coefficients) {
    v = in.number("coefficients");
    in.end_line("coefficients");
  }
  t.rows.resize(in.header("rows"));
  for (GuardRow& r : t.rows) {
    r.coef = in.index("rows.coef");
    r.ref_count = in.index("rows.ref_count");
    r.bound = in.number("rows.bound");
    r.ref_error = in.number("rows.ref_error");
    r.strict = in.flag("rows.strict");
    in.end_line("rows");
  }
  t.regions.resize(in.header("regions"));
  for (GuardRegion& g : t.regions) {
    g.row_begin = in.index("regions.row_begin");
    g.row_end = in.index("regions.row_end");
    g.exact = in.flag("regions.exact");
    g.available = in.flag("regions.available");
    in.end_line("regions");
  }
  t.boxes.resize(in.header("boxes"));
  for (GuardBox& b : t.boxes) {
    b.begin = in.index("boxes.begin");
    b.dim = in.index("boxes.dim");
    b.open = in.flag("boxes.open");
    in.end_line("boxes");
  }
  const std::size_t nb = in.header("box_bounds");
  t.box_lower.resize(nb);
  t.box_upper.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    t.box_lower[k] = in.number("box_bounds.lower");
    t.box_upper[k] = in.number("box_bounds.upper");
    in.end_line("box_bounds");
  }
  t.ref_values.resize(in.header("ref_values"));
  for (double& v : t.ref_values) {
    v = in.number("ref_values");
    in.end_line("ref_values");
  }
  t.modes.resize(in.header("modes"));
  for (GuardMode& m : t.modes) {
    m.name = in.name("modes.name");
    m.ref_dim = in.index("modes.ref_dim");
    m.references = in.index("modes.references");
    m.initial = in.index("modes.initial", true);
    m.constraints = in.index("modes.constraints", true);
    in.end_line("modes");
  }
  t.transitions.resize(in.header("transitions"));
  for (GuardTransition& x : t.transitions) {
    x.from = in.index("transitions.from");
    x.to = in.index("transitions.to");
    x.from_refs = in.index("transitions.from_refs");
    x.to_refs = in.index("transitions.to_refs");
    x.entry_lower = in.number("transitions.entry_lower");
    x.entry_upper = in.number("transitions.entry_upper");
    x.default_to_ref = in.index("transitions.default_to_ref");
    in.end_line("transitions");
  }
  t.plan_steps.resize(in.header("plan_steps"));
  for (GuardPlanStep& s : t.plan_steps) {
    s.mode = in.index("plan_steps.mode");
    s.reference = in.index("plan_steps.reference");
    s.allowed = in.index("plan_steps.allowed");
    in.end_line("plan_steps");
  }
  t.plan_switches.resize(in.header("plan_switches"));
  for (GuardPlanSwitch& s : t.plan_switches) {
    s.entry_lower = in.number("plan_switches.entry_lower");
    s.entry_upper = in.number("plan_switches.entry_upper");
    in.end_line("plan_switches");
  }
  if (in.token() != "end") in.fail("end", "'end' after the last section");
  in.end_line("end");
  validate(t);
  return t;
}

}  // namespace switchyard::supervisor
