// golden_diff EXPECTED ACTUAL: exit 0 when the two files are byte-identical, else 1 with the
// first differing line of each, a few lines before it, and the enclosing JSON lines (the lines
// above it with less indentation, as dump(2) lays out the graph JSON), so a failing golden test
// says where the results moved. Exit 2 when a file cannot be read.
#include <cstddef>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

bool read_lines(const char* path, std::vector<std::string>& lines) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (!text.empty() && text.back() == '\n') lines.emplace_back();  // a final newline is a line end
  return true;
}

std::size_t indent_of(const std::string& s) {
  const std::size_t n = s.find_first_not_of(' ');
  return n == std::string::npos ? s.size() : n;
}

// The lines above `at` that open the objects and arrays enclosing it, outermost first.
std::vector<std::size_t> enclosing(const std::vector<std::string>& lines, std::size_t at) {
  std::vector<std::size_t> out;
  std::size_t level = at < lines.size() ? indent_of(lines[at]) : 0;
  for (std::size_t q = at; q-- > 0 && level > 0;) {
    const std::size_t ind = indent_of(lines[q]);
    if (ind < level) {
      out.insert(out.begin(), q);
      level = ind;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: golden_diff EXPECTED ACTUAL\n";
    return 2;
  }
  std::vector<std::string> want, got;
  if (!read_lines(argv[1], want)) {
    std::cerr << "golden_diff: cannot read " << argv[1] << "\n";
    return 2;
  }
  if (!read_lines(argv[2], got)) {
    std::cerr << "golden_diff: cannot read " << argv[2] << "\n";
    return 2;
  }
  std::size_t at = 0;
  while (at < want.size() && at < got.size() && want[at] == got[at]) ++at;
  if (at == want.size() && at == got.size()) return 0;
  std::cout << argv[2] << " differs from " << argv[1] << " first at line " << at + 1 << " (" << want.size()
            << " lines expected, " << got.size() << " written)\n";
  std::cout << "enclosing (expected file):\n";
  for (std::size_t q : enclosing(want, at)) {
    std::cout << "  " << q + 1 << ": " << want[q] << "\n";
    // An array element: its first members name it ("from", "to", "name").
    if (want[q].find_first_not_of(' ') != std::string::npos && want[q].substr(want[q].find_first_not_of(' ')) == "{")
      for (std::size_t m = q + 1; m < at && m < q + 3; ++m)
        if (want[m].find(": \"") != std::string::npos) std::cout << "  " << m + 1 << ": " << want[m] << "\n";
  }
  const std::size_t from = at >= 3 ? at - 3 : 0;
  std::cout << "context:\n";
  for (std::size_t q = from; q < at; ++q) std::cout << "  " << q + 1 << ": " << want[q] << "\n";
  std::cout << "expected:\n";
  for (std::size_t q = at; q < want.size() && q < at + 3; ++q) std::cout << "- " << q + 1 << ": " << want[q] << "\n";
  std::cout << "written:\n";
  for (std::size_t q = at; q < got.size() && q < at + 3; ++q) std::cout << "+ " << q + 1 << ": " << got[q] << "\n";
  return 1;
}
