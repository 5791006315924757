#pragma once
// Plain C99 for a guard table (switchyard export --lang c; docs/supervisor.md): const tables
// and the supervisor's queries with the same floating-point operations in the same order, so
// that the C code decides bit for bit as switchyard::supervisor does. No allocation, no
// recursion, no global state that changes. Compile without floating-point contraction
// (-ffp-contract=off; ISO C modes of GCC and Clang default to it on x86-64).

#include <string>
#include <string_view>

#include <vector>

#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/supervisor/guard_table.hpp>

namespace switchyard::graph {

struct CGuardCode {
  std::string header;  ///< NAME.h: the API and the table's sizes as macros
  std::string source;  ///< NAME.c: the tables and the queries
};

/// The modes' closed-loop error dynamics as C99 (for examples and plant-in-the-loop tests of
/// the exported guards, not part of the supervisor): NAME_dynamics.h/.c with
/// `void sy_error_rate(uint32_t mode, const double* r, const double* x, double* dx)`: on the
/// tracked coordinates dx = A (x − x*(r)) (disturbance zero), on the free ones dx = 0.
CGuardCode dynamics_c_code(const std::vector<reach::SetpointMode>& modes, std::string_view name = "sy_guards");

/// `name` is the file stem the source includes ("NAME.h"), made of [A-Za-z0-9_]. Validates the
/// table first (std::invalid_argument).
CGuardCode guard_c_code(const supervisor::GuardTable& table, std::string_view name = "sy_guards");

}  // namespace switchyard::graph
