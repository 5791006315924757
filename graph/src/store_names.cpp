// The names inside stored texts (store_names.hpp).

#include <switchyard/graph/store_names.hpp>

#include <stdexcept>

#include <fmt/format.h>

#include <switchyard/graph/store_codec.hpp>

namespace switchyard::graph {

namespace {

constexpr char kOpen = '\x1e', kClose = '\x1f';

std::string mode_placeholder(std::size_t i) { return fmt::format("{}{}{}", kOpen, i, kClose); }
std::string target_placeholder(std::size_t j) { return fmt::format("{}T{}{}", kOpen, j, kClose); }
std::string state_placeholder(std::size_t c) { return fmt::format("{}X{}{}", kOpen, c, kClose); }
const std::string kFromText = std::string{kOpen} + "F" + kClose;
const std::string kToText = std::string{kOpen} + "T" + kClose;

// The library's modes under placeholder names: mode_placeholder(i), or target_placeholder(i)
// for the copies that are the targets of pairs.
std::vector<reach::SetpointMode> renamed_modes(const ModeLibrary& lib, bool targets) {
  std::vector<reach::SetpointMode> out = lib.modes;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (lib.modes[i].name.find(kOpen) != std::string::npos)
      throw std::invalid_argument(fmt::format("build_graph_with_store: mode {} has a name with the byte 0x1e", i));
    if (lib.modes[i].state_names != lib.modes[0].state_names)
      throw std::invalid_argument(fmt::format("build_graph_with_store: modes '{}' and '{}' name the states differently",
                                              lib.modes[0].name, lib.modes[i].name));
    out[i].name = targets ? target_placeholder(i) : mode_placeholder(i);
    for (std::size_t c = 0; c < out[i].state_names.size(); ++c)
      if (!out[i].state_names[c].empty()) out[i].state_names[c] = state_placeholder(c);
  }
  return out;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

}  // namespace

PlaceholderModes placeholder_modes(const ModeLibrary& library) { return {renamed_modes(library, false), renamed_modes(library, true)}; }

std::string store_text(std::string_view text, std::size_t i, std::size_t j) {
  std::string s(text);
  if (s.find(kOpen) == std::string::npos) return s;
  replace_all(s, mode_placeholder(i), kFromText);
  replace_all(s, target_placeholder(j), kToText);
  for (std::size_t at = s.find(kOpen); at != std::string::npos; at = s.find(kOpen, at + 1)) {
    const char c = at + 1 < s.size() ? s[at + 1] : '\0';
    const bool known = s.compare(at, kFromText.size(), kFromText) == 0 || s.compare(at, kToText.size(), kToText) == 0 ||
                       (c == 'X' && at + 2 < s.size() && s[at + 2] >= '0' && s[at + 2] <= '9');
    if (!known) throw std::logic_error("build_graph_with_store: a pair's text names a third mode");
  }
  return s;
}

std::string output_text(std::string_view text, const reach::SetpointMode& from, const reach::SetpointMode& to) {
  std::string out;
  out.reserve(text.size() + 32);
  std::size_t pos = 0;
  for (std::size_t at = text.find(kOpen); at != std::string_view::npos; at = text.find(kOpen, pos)) {
    out.append(text.substr(pos, at - pos));
    const std::size_t close = text.find(kClose, at + 1);
    if (close == std::string_view::npos) throw StoreFormatError("a stored text with an unterminated placeholder");
    const std::string_view key = text.substr(at + 1, close - at - 1);
    if (key == "F") {
      out += from.name;
    } else if (key == "T") {
      out += to.name;
    } else if (key.size() >= 2 && key[0] == 'X' && key.size() <= 8 && key.find_first_not_of("0123456789", 1) == std::string_view::npos) {
      const std::size_t c = std::stoul(std::string(key.substr(1)));
      if (c >= from.state_names.size()) throw StoreFormatError("a stored text names a state coordinate the mode lacks");
      out += from.state_names[c];
    } else {
      throw StoreFormatError("a stored text with an unknown placeholder");
    }
    pos = close + 1;
  }
  out.append(text.substr(pos));
  return out;
}

}  // namespace switchyard::graph
