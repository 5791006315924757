#pragma once
// The names inside stored texts (docs/graph.md, "The incremental store", "Names in texts").
//
// A pair's texts name its two modes and the state coordinates. The store keys results by
// content only, so the analysis runs on copies of the modes whose names are placeholders that
// no library name can contain: source mode i is "\x1e<i>\x1f", target mode j (a second copy,
// so that a pair (i, i) also names two modes) "\x1eT<j>\x1f", state c "\x1eX<c>\x1f". Before a
// result is stored, its two modes' placeholders become "\x1eF\x1f" (from) and "\x1eT\x1f"
// (to); on the way out they become the library's names. The names enter the analysis only as
// text (plain "{}" substitution), so the texts come out as a build with the real names writes
// them.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <switchyard/graph/library.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::graph {

/// The library's modes under placeholder names: `sources[i]` is mode i as the source of a
/// pair, `targets[j]` mode j as its target.
struct PlaceholderModes {
  std::vector<reach::SetpointMode> sources, targets;
};

/// Throws std::invalid_argument when a mode's name holds the byte 0x1e or the modes name
/// the states differently.
PlaceholderModes placeholder_modes(const ModeLibrary& library);

/// A text of the pair (i, j), analysed on placeholder_modes, as the store keeps it. Throws
/// std::logic_error when the text names a third mode.
std::string store_text(std::string_view text, std::size_t i, std::size_t j);

/// A stored text with the library's names of the pair's modes. Throws StoreFormatError
/// (store_codec.hpp) on placeholders that store_text does not write.
std::string output_text(std::string_view text, const reach::SetpointMode& from, const reach::SetpointMode& to);

}  // namespace switchyard::graph
