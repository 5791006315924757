// A scan of a library file's text before toml++ parses it (toml_prescan.hpp).

#include "toml_prescan.hpp"

#include <vector>

#include <fmt/format.h>

namespace switchyard::graph::detail {

namespace {

bool bare_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

/// A cursor over the text that keeps the line and column (1-based) of the current character.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : t_(text), file_(file) {}

  void run() {
    bool line_start = true;  // at the start of a line, outside any value
    bool expect_key = true;  // the next token is a key (line start at depth 0, or inside { })
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\n') {
        advance(1);
        line_start = stack_.empty();
        expect_key = stack_.empty();
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        advance(1);
        continue;
      }
      if (c == '#') {
        while (i_ < t_.size() && t_[i_] != '\n') advance(1);
        continue;
      }
      if (c == '[' && line_start && stack_.empty()) {
        header();
        line_start = expect_key = false;
        continue;
      }
      if (expect_key && (bare_key_char(c) || c == '"' || c == '\'')) {
        key();
        line_start = expect_key = false;
        continue;
      }
      if (c == '"' || c == '\'') {
        string();
        line_start = expect_key = false;
        continue;
      }
      if (static_cast<unsigned char>(c) >= 0x80) non_ascii();
      if (c == '[' || c == '{') {
        stack_.push_back(c);
        if (stack_.size() > kMaxNesting) {
          fail(line_, col_, fmt::format("expected arrays and inline tables nested at most {} deep", kMaxNesting));
        }
        advance(1);
        expect_key = c == '{';
        line_start = false;
        continue;
      }
      if ((c == ']' || c == '}') && !stack_.empty()) stack_.pop_back();
      expect_key = c == ',' && !stack_.empty() && stack_.back() == '{';
      line_start = false;
      advance(1);
    }
  }

 private:
  static constexpr std::size_t kMaxNesting = kMaxTomlNesting;

  [[noreturn]] void fail(std::size_t line, std::size_t col, const std::string& what) const {
    throw LoadError(file_, static_cast<long>(line), static_cast<long>(col), "syntax", "expected valid TOML: " + what);
  }

  // toml++ 3.3 reaches an unreachable branch classifying some non-ASCII characters as
  // whitespace (found by the fuzz target); outside strings and comments TOML allows none.
  [[noreturn]] void non_ascii() const {
    fail(line_, col_, "non-ASCII characters are only allowed inside string values and comments");
  }

  void advance(std::size_t k) {
    for (std::size_t e = std::min(i_ + k, t_.size()); i_ < e; ++i_) {
      if (t_[i_] == '\n') {
        ++line_;
        col_ = 1;
      } else {
        ++col_;
      }
    }
  }

  void string() {
    const char q = t_[i_];
    const bool multi = t_.substr(i_, 3) == std::string(3, q);
    const std::string close = multi ? std::string(3, q) : std::string(1, q);
    advance(close.size());
    while (i_ < t_.size() && t_.substr(i_, close.size()) != close) {
      if (!multi && t_[i_] == '\n') return;
      advance(q == '"' && t_[i_] == '\\' ? 2 : 1);
    }
    advance(close.size());
  }

  /// A dotted key: segments (bare or quoted) separated by dots; toml++ nests one table per
  /// segment recursively, so their number is bounded here.
  void key() {
    const std::size_t l = line_, k = col_;
    std::size_t segments = 0;
    while (i_ < t_.size()) {
      if (t_[i_] == '"' || t_[i_] == '\'') {
        string();
      } else {
        while (i_ < t_.size() && bare_key_char(t_[i_])) advance(1);
      }
      if (++segments > kMaxKeySegments) {
        fail(l, k, fmt::format("expected a key of at most {} dotted parts", kMaxKeySegments));
      }
      while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t')) advance(1);
      if (i_ >= t_.size() || t_[i_] != '.') return;
      advance(1);
      while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t')) advance(1);
    }
  }

  // toml++ 3.3 asserts (undefined behaviour under NDEBUG) on a table header whose first key
  // character is neither a bare-key character nor a quote, e.g. `[$a]` (found by the fuzz
  // target): report it as the syntax error it is.
  void header() {
    const std::size_t l = line_, k = col_;
    advance(t_.substr(i_, 2) == "[[" ? 2 : 1);
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t')) advance(1);
    if (i_ >= t_.size() || !(bare_key_char(t_[i_]) || t_[i_] == '"' || t_[i_] == '\'')) {
      fail(l, k, "a table header [name] or [[name]] starting with a bare key (A-Za-z0-9_-) or a quoted key");
    }
    key();
    while (i_ < t_.size() && t_[i_] != ']' && t_[i_] != '\n') {
      if (static_cast<unsigned char>(t_[i_]) >= 0x80) non_ascii();
      advance(1);
    }
  }

  std::string_view t_;
  const std::string& file_;
  std::size_t i_ = 0, line_ = 1, col_ = 1;
  std::vector<char> stack_;  // open '[' and '{' of values
};

}  // namespace

void prescan_toml(std::string_view text, const std::string& file) { Scanner(text, file).run(); }

}  // namespace switchyard::graph::detail
