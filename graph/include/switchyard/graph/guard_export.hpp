#pragma once
// Guard tables for the on-line supervisor (docs/supervisor.md): the modes' initial sets
// S_i(r) and constraint sets X_i as linear inequalities in the plant state, with the
// reference's shift folded in, plus a plan's steps or a graph's transitions.
//
// Soundness of what is written: a region marked exact is the set itself (boxes, H-polytopes:
// their own rows); any other region is inside the set in exact arithmetic (an inscribed
// polytope of a ball, the exact facets of a 2-D zonotope with bounds rounded inward, a box for
// an axis-aligned zonotope). Every bound and reference coefficient is computed with outward
// rounding (switchyard::Interval) and rounded towards the inside; the coefficients' errors are
// in GuardRow::ref_error. A block with no such inner polytope (a zonotope above 2-D that is not
// a box, a degenerate zonotope) makes the region unavailable: its guard never holds.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/supervisor/guard_table.hpp>
#include <switchyard/supervisor/supervisor.hpp>

namespace switchyard::graph {

/// The modes only (S_i, X_i, R_i): no transitions, no plan. Throws std::invalid_argument for
/// no modes, different state dimensions or names not made of [A-Za-z0-9_].
supervisor::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes);
/// The modes and a plan over them (its steps' references and allowed sets, its switches' t*).
supervisor::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes, const Plan& plan);
/// The modes and every transition of the graph (R_i^ij, R_j^ij, entry times; each target
/// reference default is choose_reference(R_j^ij)).
supervisor::GuardTable guard_table(const std::vector<reach::SetpointMode>& modes, const ConsistentGraph& graph);

/// Test vectors for the exported code (docs/supervisor.md, "Test vectors"): `count` queries
/// on states sampled around each set (inside, outside, and on or next to a row's boundary:
/// projected onto it, then moved by 0-4 nextafter steps or a relative 10^-9..10^-15), each
/// with the supervisor's answer.
/// Line format: "I mode r... x... code", "C mode x... code", "T t r_from... r_to... x... code",
/// "P step rule time x... code", numbers as hexadecimal floats.
std::string guard_test_vectors(const std::vector<reach::SetpointMode>& modes, const supervisor::Supervisor& supervisor,
                               std::size_t count, std::uint64_t seed);

/// A random state around S_i(r) (sample_initial_state scaled by a random factor in
/// [0, spread] about its centre) and, with probability 1/2, moved onto the boundary of a
/// random row of `region`, then 0-4 nextafter steps or a relative 10^-9..10^-15 beside it.
/// The tests' sampler.
Eigen::VectorXd sample_near_region(const reach::SetpointMode& mode, const Eigen::VectorXd& r,
                                   const supervisor::GuardTable& table, std::uint32_t region, double spread,
                                   std::mt19937_64& rng);

}  // namespace switchyard::graph
