#pragma once
// A scan of a library file's text before toml++ parses it (private header). It rejects, as
// LoadError with the position, what toml++ 3.3 would crash on or recurse too deep for: dotted
// keys and table headers with more than kMaxKeySegments parts (one recursion per part: a key
// 50,000 parts deep overflows the stack), arrays and inline tables nested more than
// kMaxTomlNesting deep, table headers that do not start with a key character, and non-ASCII
// characters outside strings and comments.

#include <cstddef>
#include <string>
#include <string_view>

#include <switchyard/graph/library.hpp>

namespace switchyard::graph::detail {

inline constexpr std::size_t kMaxKeySegments = 32;
inline constexpr std::size_t kMaxTomlNesting = 64;

/// Throws LoadError (field "syntax") at the first problem found.
void prescan_toml(std::string_view text, const std::string& file);

}  // namespace switchyard::graph::detail
