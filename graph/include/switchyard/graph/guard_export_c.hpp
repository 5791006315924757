#pragma once
// Plain C99 for a guard table (switchyard export --lang c; docs/supervisor.md): const tables
// and the supervisor's queries with the same floating-point operations in the same order, so
// that the C code decides bit for bit as switchyard::supervisor does. No allocation, no
// recursion, no global state that changes. Compile without floating-point contraction
// (-ffp-contract=off; ISO C modes of GCC and Clang default to it on x86-64).

#include <string>
#include <string_view>

#include <switchyard/supervisor/guard_table.hpp>

namespace switchyard::graph {

struct CGuardCode {
  std::string header;  ///< NAME.h: the API and the table's sizes as macros
  std::string source;  ///< NAME.c: the tables and the queries
};

/// `name` is the file stem the source includes ("NAME.h"), made of [A-Za-z0-9_]. Validates the
/// table first (std::invalid_argument).
CGuardCode guard_c_code(const supervisor::GuardTable& table, std::string_view name = "sy_guards");

}  // namespace switchyard::graph
