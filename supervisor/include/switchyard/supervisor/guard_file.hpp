#pragma once
// The guard file: a GuardTable as line-based text (docs/supervisor.md, "Guard file format").
// First line "switchyard-guards 1"; then one section per array, "NAME COUNT" followed by COUNT
// records, one per line; "end". Numbers are C99 hexadecimal floats (exact, locale-free:
// -0x1.8p+1, inf, -inf), indices decimal, a missing index "-".

#include <string>
#include <string_view>

#include <switchyard/supervisor/guard_table.hpp>

namespace switchyard::supervisor {

/// The table as a guard file (validate()s it first).
std::string format_guard_file(const GuardTable& table);

/// Reads a guard file. Throws std::invalid_argument "source:line:column: field: expected ..."
/// for malformed text, and validate()'s message for a table that is inconsistent.
GuardTable parse_guard_file(std::string_view text, std::string_view source_name = "<guards>");

/// A double as a C99 hexadecimal float literal ("0x1.8p+1", "-0x0p+0", "inf", "-inf").
std::string hex_double(double v);

}  // namespace switchyard::supervisor
