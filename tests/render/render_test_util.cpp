#include "render_test_util.hpp"

#include <cctype>
#include <cstdlib>
#include <vector>

namespace rt {

std::string xml_problem(const std::string& s, const std::string& count_name, int& count) {
  count = 0;
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool root_seen = false;
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '_' || c == '.';
  };
  while (i < s.size()) {
    if (s[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root element";
      if (s[i] == '&') {
        const std::size_t semi = s.find(';', i);
        if (semi == std::string::npos || semi - i > 10) return "bad entity reference";
      }
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t e = s.find("-->", i);
      if (e == std::string::npos) return "unterminated comment";
      i = e + 3;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0) {
      const std::size_t e = s.find("?>", i);
      if (e == std::string::npos) return "unterminated processing instruction";
      i = e + 2;
      continue;
    }
    if (s.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t e = s.find("]]>", i);
      if (e == std::string::npos) return "unterminated CDATA";
      i = e + 3;
      continue;
    }
    const bool closing = i + 1 < s.size() && s[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t n0 = j;
    while (j < s.size() && is_name(s[j])) ++j;
    if (j == n0) return "tag without a name at offset " + std::to_string(i);
    const std::string name = s.substr(n0, j - n0);
    if (closing) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || s[j] != '>') return "bad closing tag " + name;
      if (stack.empty() || stack.back() != name) return "closing tag " + name + " does not match";
      stack.pop_back();
      i = j + 1;
      continue;
    }
    // attributes
    bool self_close = false;
    for (;;) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) return "unterminated tag " + name;
      if (s[j] == '>') { ++j; break; }
      if (s[j] == '/' && j + 1 < s.size() && s[j + 1] == '>') { self_close = true; j += 2; break; }
      const std::size_t a0 = j;
      while (j < s.size() && is_name(s[j])) ++j;
      if (j == a0) return "bad attribute in " + name;
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || s[j] != '=') return "attribute without value in " + name;
      ++j;
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || (s[j] != '"' && s[j] != '\'')) return "unquoted attribute in " + name;
      const char q = s[j];
      const std::size_t e = s.find(q, j + 1);
      if (e == std::string::npos) return "unterminated attribute in " + name;
      if (s.substr(j + 1, e - j - 1).find('<') != std::string::npos) return "'<' in attribute of " + name;
      j = e + 1;
    }
    if (stack.empty()) {
      if (root_seen) return "second root element " + name;
      root_seen = true;
    }
    if (name == count_name) ++count;
    if (!self_close) stack.push_back(name);
    i = j;
  }
  if (!stack.empty()) return "unclosed element " + stack.back();
  if (!root_seen) return "no root element";
  return {};
}

std::string pdf_problem(const std::string& pdf, int& objects) {
  objects = 0;
  if (pdf.rfind("%PDF-1.", 0) != 0) return "no %PDF-1.x header";
  const std::size_t eof = pdf.rfind("%%EOF");
  if (eof == std::string::npos) return "no %%EOF";
  const std::size_t sx = pdf.rfind("startxref");
  if (sx == std::string::npos) return "no startxref";
  const long off = std::strtol(pdf.c_str() + sx + 9, nullptr, 10);
  if (off <= 0 || static_cast<std::size_t>(off) >= pdf.size()) return "startxref out of range";
  if (pdf.compare(static_cast<std::size_t>(off), 4, "xref") != 0) return "startxref does not point at xref";
  const char* p = pdf.c_str() + off + 4;
  char* end = nullptr;
  const long first = std::strtol(p, &end, 10);
  const long n = std::strtol(end, &end, 10);
  if (n <= 0) return "empty xref table";
  while (*end == '\r' || *end == '\n' || *end == ' ') ++end;
  for (long k = 0; k < n; ++k) {
    const char* e = end + 20 * k;  // each entry is exactly 20 bytes
    if (static_cast<std::size_t>(e - pdf.c_str()) + 20 > pdf.size()) return "xref table truncated";
    const long o = std::strtol(e, nullptr, 10);
    const char kind = e[17];
    if (kind == 'f') continue;
    if (kind != 'n') return "bad xref entry kind";
    const std::string head = std::to_string(first + k) + " 0 obj";
    if (pdf.compare(static_cast<std::size_t>(o), head.size(), head) != 0)
      return "xref entry " + std::to_string(first + k) + " does not point at its object";
    ++objects;
  }
  const std::size_t tr = pdf.find("trailer", static_cast<std::size_t>(off));
  if (tr == std::string::npos || pdf.find("/Root", tr) == std::string::npos) return "no trailer with /Root";
  return {};
}

}  // namespace rt
