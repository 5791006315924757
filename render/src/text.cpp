#include "text_layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string_view>
#include <utility>

namespace switchyard::render {
namespace detail {
namespace {

struct Node {
  std::string text;
  std::vector<Node> group;
  bool is_group = false;
  int accent = 0;
  std::vector<Node> sub;
  std::vector<Node> sup;
  bool has_sub = false;
  bool has_sup = false;
};

struct Symbol {
  std::string_view name;
  std::string_view utf8;
};

constexpr std::array<Symbol, 68> kSymbols{{
    {"alpha", "α"},   {"beta", "β"},      {"gamma", "γ"},    {"delta", "δ"},
    {"epsilon", "ε"}, {"varepsilon", "ε"}, {"zeta", "ζ"},    {"eta", "η"},
    {"theta", "θ"},   {"vartheta", "ϑ"},  {"iota", "ι"},     {"kappa", "κ"},
    {"lambda", "λ"},  {"mu", "μ"},        {"nu", "ν"},       {"xi", "ξ"},
    {"pi", "π"},      {"rho", "ρ"},       {"sigma", "σ"},    {"tau", "τ"},
    {"upsilon", "υ"}, {"phi", "φ"},       {"varphi", "φ"},   {"chi", "χ"},
    {"psi", "ψ"},     {"omega", "ω"},     {"Gamma", "Γ"},    {"Delta", "Δ"},
    {"Theta", "Θ"},   {"Lambda", "Λ"},    {"Xi", "Ξ"},       {"Pi", "Π"},
    {"Sigma", "Σ"},   {"Upsilon", "Υ"},   {"Phi", "Φ"},      {"Psi", "Ψ"},
    {"Omega", "Ω"},   {"in", "∈"},        {"notin", "∉"},    {"times", "×"},
    {"cap", "∩"},     {"cup", "∪"},       {"to", "→"},       {"rightarrow", "→"},
    {"leftarrow", "←"}, {"infty", "∞"},   {"pm", "±"},       {"leq", "≤"},
    {"le", "≤"},      {"geq", "≥"},       {"ge", "≥"},       {"neq", "≠"},
    {"approx", "≈"},  {"cdot", "·"},      {"subseteq", "⊆"}, {"subset", "⊂"},
    {"emptyset", "∅"}, {"forall", "∀"},   {"exists", "∃"},   {"partial", "∂"},
    {"nabla", "∇"},   {"sim", "∼"},       {"ldots", "…"},    {"dots", "…"},
    {"mathbb{R}", "ℝ"}, {"R", "ℝ"},       {"langle", "⟨"},   {"rangle", "⟩"},
}};

int accent_of(std::string_view name) {
  if (name == "dot") return 1;
  if (name == "ddot") return 2;
  if (name == "bar" || name == "overline") return 3;
  if (name == "hat") return 4;
  return 0;
}

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  std::vector<Node> parse_seq(bool in_group) {
    std::vector<Node> out;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '}') {
        ++i_;
        if (in_group) return out;
        out.push_back(text_node("}"));
      } else if (c == '{') {
        ++i_;
        Node g;
        g.is_group = true;
        g.group = parse_seq(true);
        out.push_back(std::move(g));
      } else if (c == '_' || c == '^') {
        ++i_;
        std::vector<Node> arg = parse_arg();
        const bool sup = c == '^';
        if (out.empty() || (sup ? out.back().has_sup : out.back().has_sub)) out.push_back(Node{});
        Node& base = out.back();
        if (sup) {
          base.sup = std::move(arg);
          base.has_sup = true;
        } else {
          base.sub = std::move(arg);
          base.has_sub = true;
        }
      } else if (c == '\\') {
        out.push_back(parse_command());
      } else {
        const std::string cp = code_point();
        if ((cp == "\u0307" || cp == "\u0308") && !out.empty() && !out.back().has_sub &&
            !out.back().has_sup) {
          out.back().accent = cp == "\u0307" ? 1 : 2;
        } else {
          out.push_back(text_node(cp));
        }
      }
    }
    return out;
  }

 private:
  static Node text_node(std::string t) {
    Node n;
    n.text = std::move(t);
    return n;
  }

  std::string code_point() {
    const auto lead = static_cast<unsigned char>(s_[i_]);
    std::size_t len = 1;
    if (lead >= 0xF0) len = 4;
    else if (lead >= 0xE0) len = 3;
    else if (lead >= 0xC0) len = 2;
    len = std::min(len, s_.size() - i_);
    std::string out(s_.substr(i_, len));
    i_ += len;
    return out;
  }

  std::vector<Node> parse_arg() {
    while (i_ < s_.size() && s_[i_] == ' ') ++i_;
    if (i_ >= s_.size()) return {};
    if (s_[i_] == '{') {
      ++i_;
      return parse_seq(true);
    }
    if (s_[i_] == '\\') return {parse_command()};
    return {text_node(code_point())};
  }

  Node parse_command() {
    ++i_;  // the backslash
    if (i_ >= s_.size()) return text_node("\\");
    std::size_t j = i_;
    while (j < s_.size() && ((s_[j] >= 'a' && s_[j] <= 'z') || (s_[j] >= 'A' && s_[j] <= 'Z'))) ++j;
    if (j == i_) {  // \{ \} \_ \^ \\ \, and any other single character
      const char c = s_[i_];
      if (c == ',') {
        ++i_;
        return text_node("\u2009");
      }
      return text_node(code_point());
    }
    const std::string_view name = s_.substr(i_, j - i_);
    i_ = j;
    if (const int acc = accent_of(name); acc != 0) {
      std::vector<Node> arg = parse_arg();
      if (arg.size() == 1 && !arg[0].is_group && !arg[0].has_sub && !arg[0].has_sup) {
        arg[0].accent = acc;
        return std::move(arg[0]);
      }
      Node g;
      g.is_group = true;
      g.group = std::move(arg);
      g.accent = acc;
      return g;
    }
    if (name == "mathbb" && i_ + 2 < s_.size() && s_.substr(i_, 3) == "{R}") {
      i_ += 3;
      return text_node("ℝ");
    }
    if (name == "mathrm" || name == "text" || name == "mathit") {
      Node g;
      g.is_group = true;
      g.group = parse_arg();
      return g;
    }
    for (const Symbol& sym : kSymbols)
      if (sym.name == name) {
        // a space after a command word only ends the command
        if (i_ < s_.size() && s_[i_] == ' ') ++i_;
        return text_node(std::string(sym.utf8));
      }
    std::string lit(1, '\\');
    lit.append(name.data(), name.size());
    return text_node(std::move(lit));
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

constexpr double kCap = 0.73;      // cap height of DejaVu Sans, em
constexpr double kDescent = 0.22;  // descender depth used for layout, em
constexpr double kScript = 0.7;

struct Layouter {
  cairo_t* cr;
  TextLayout out;

  double advance(const std::string& t, double size, TextRun& run) {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, t.c_str(), &e);
    run.ink_left = e.x_bearing;
    run.ink_right = e.x_bearing + e.width;
    run.ink_top = -e.y_bearing;
    return e.x_advance;
  }

  void note_box(double top, double bottom_depth) {
    out.ascent = std::max(out.ascent, top);
    out.descent = std::max(out.descent, bottom_depth);
  }

  // Lays out a sequence starting at pen x; returns the pen after it.
  double lay(const std::vector<Node>& seq, double size, double rise, double x) {
    for (const Node& n : seq) {
      const double start = x;
      double top = rise + kCap * size;
      if (n.is_group) {
        const std::size_t first = out.runs.size();
        x = lay(n.group, size, rise, x);
        if (n.accent != 0) {
          TextRun acc;
          acc.size = size;
          acc.x = start;
          acc.rise = rise;
          acc.accent = n.accent;
          acc.ink_left = 0.0;
          acc.ink_right = x - start;
          acc.ink_top = kCap * size;
          for (std::size_t k = first; k < out.runs.size(); ++k)
            acc.ink_top = std::max(acc.ink_top, out.runs[k].ink_top + out.runs[k].rise - rise);
          out.runs.push_back(acc);
          top = rise + acc.ink_top + 0.3 * size;
        }
      } else if (!n.text.empty()) {
        TextRun run;
        run.text = n.text;
        run.size = size;
        run.x = x;
        run.rise = rise;
        run.accent = n.accent;
        x += advance(n.text, size, run);
        if (n.accent != 0) top = std::max(top, rise + run.ink_top + 0.3 * size);
        out.runs.push_back(std::move(run));
      }
      note_box(top, kDescent * size - rise);
      if (n.has_sub || n.has_sup) {
        const double ss = size * kScript;
        double xe = x;
        if (n.has_sub) {
          const double drop = n.has_sup ? 0.26 : 0.2;
          xe = std::max(xe, lay(n.sub, ss, rise - drop * size, x));
        }
        if (n.has_sup) xe = std::max(xe, lay(n.sup, ss, rise + 0.42 * size, x + 0.03 * size));
        x = xe;
      }
    }
    return x;
  }
};

}  // namespace

void select_font(cairo_t* cr, std::string_view family) {
  const std::string fam(family);
  cairo_select_font_face(cr, fam.c_str(), CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

TextLayout layout_text(cairo_t* cr, std::string_view markup, double size, std::string_view family) {
  cairo_save(cr);
  select_font(cr, family);
  Parser p(markup);
  const std::vector<Node> seq = p.parse_seq(false);
  Layouter l{cr, {}};
  l.out.width = l.lay(seq, size, 0.0, 0.0);
  if (seq.empty()) l.out.width = 0.0;
  cairo_restore(cr);
  return l.out;
}

void draw_layout(cairo_t* cr, const TextLayout& t, double x, double y, Color color,
                 std::string_view family) {
  cairo_save(cr);
  select_font(cr, family);
  cairo_set_source_rgba(cr, color.r, color.g, color.b, color.a);
  for (const TextRun& r : t.runs) {
    const double bx = x + r.x;
    const double by = y - r.rise;
    if (!r.text.empty()) {
      cairo_set_font_size(cr, r.size);
      cairo_move_to(cr, bx, by);
      cairo_show_text(cr, r.text.c_str());
    }
    if (r.accent == 0) continue;
    const double cx = bx + 0.5 * (r.ink_left + r.ink_right);
    const double ay = by - r.ink_top - 0.16 * r.size;
    const double dot = 0.065 * r.size;
    cairo_new_path(cr);
    switch (r.accent) {
      case 1:
        cairo_arc(cr, cx, ay, dot, 0.0, 2.0 * std::numbers::pi);
        cairo_fill(cr);
        break;
      case 2:
        cairo_arc(cr, cx - 0.13 * r.size, ay, dot, 0.0, 2.0 * std::numbers::pi);
        cairo_fill(cr);
        cairo_arc(cr, cx + 0.13 * r.size, ay, dot, 0.0, 2.0 * std::numbers::pi);
        cairo_fill(cr);
        break;
      case 3:
        cairo_set_line_width(cr, 0.06 * r.size);
        cairo_move_to(cr, bx + r.ink_left, ay);
        cairo_line_to(cr, bx + r.ink_right, ay);
        cairo_stroke(cr);
        break;
      case 4:
        cairo_set_line_width(cr, 0.06 * r.size);
        cairo_move_to(cr, cx - 0.2 * r.size, ay + 0.08 * r.size);
        cairo_line_to(cr, cx, ay - 0.08 * r.size);
        cairo_line_to(cr, cx + 0.2 * r.size, ay + 0.08 * r.size);
        cairo_stroke(cr);
        break;
      default:
        break;
    }
  }
  cairo_restore(cr);
}

void anchor_offset(const TextLayout& t, Anchor a, double& dx, double& dy) {
  double hx = 0.5;  // fraction of the width left of the anchor
  double vy = 0.5;  // 0 = anchor at the top, 1 = at the bottom
  switch (a) {
    case Anchor::Center: break;
    case Anchor::Left: hx = 0.0; break;
    case Anchor::Right: hx = 1.0; break;
    case Anchor::Top: vy = 0.0; break;
    case Anchor::Bottom: vy = 1.0; break;
    case Anchor::TopLeft: hx = 0.0; vy = 0.0; break;
    case Anchor::TopRight: hx = 1.0; vy = 0.0; break;
    case Anchor::BottomLeft: hx = 0.0; vy = 1.0; break;
    case Anchor::BottomRight: hx = 1.0; vy = 1.0; break;
  }
  const double h = t.ascent + t.descent;
  dx = -hx * t.width;
  dy = t.ascent - vy * h;  // baseline below the anchor by this much
}

TextLayout draw_text(cairo_t* cr, std::string_view markup, double size, std::string_view family,
                     double x, double y, Anchor anchor, Color color, double angle,
                     Color background) {
  TextLayout t = layout_text(cr, markup, size, family);
  double dx = 0.0, dy = 0.0;
  anchor_offset(t, anchor, dx, dy);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (angle != 0.0) cairo_rotate(cr, -angle);
  if (background.a > 0.0) {
    const double pad = 0.15 * size;
    cairo_rectangle(cr, dx - pad, dy - t.ascent - pad, t.width + 2 * pad,
                    t.ascent + t.descent + 2 * pad);
    cairo_set_source_rgba(cr, background.r, background.g, background.b, background.a);
    cairo_fill(cr);
  }
  draw_layout(cr, t, dx, dy, color, family);
  cairo_restore(cr);
  return t;
}

}  // namespace detail

namespace {
struct Scratch {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(s);
  Scratch() = default;
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
  }
};
}  // namespace

TextExtent measure_text(std::string_view markup, double size_pt, std::string_view font_family) {
  Scratch sc;
  const detail::TextLayout t = detail::layout_text(sc.cr, markup, size_pt, font_family);
  return TextExtent{t.width, t.ascent, t.descent};
}

std::string plain_text(std::string_view markup) {
  Scratch sc;
  const detail::TextLayout t = detail::layout_text(sc.cr, markup, 10.0, "DejaVu Sans");
  std::string out;
  for (const detail::TextRun& r : t.runs) out += r.text;
  return out;
}

}  // namespace switchyard::render
