#pragma once
// Machine-readable results: JSON for scripts (docs/graph.md lists the fields), DOT for Graphviz.

#include <ostream>
#include <string>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/plan.hpp>

namespace switchyard::graph {

/// {"modes", "transitions", "rejected", "submodes", "links", "summary"}. Unbounded box bounds are
/// null (a null lower bound is -inf, a null upper bound +inf).
std::string graph_json(const ConsistentGraph& graph);
/// The same text, written to `os` a few MB at a time (a graph of 1000 modes gives GBs of JSON:
/// no copy of it is held in memory).
void write_graph_json(const ConsistentGraph& graph, std::ostream& os);

/// {"task", "cost", "found", "sequence", "submodes", "references", "switches", "time_bound"} when
/// found; {"task", "cost", "found": false, "status", "reason", "blocking"} otherwise.
std::string plan_json(const ConsistentGraph& graph, const PlanRequest& request, const PlanResult& result);

/// A digraph with one cluster per mode holding its submodes; solid edges are switches
/// (labelled with t*), dashed edges submode links. Modes without submodes appear as a single
/// grey node so that every mode is drawn.
std::string graph_dot(const ConsistentGraph& graph);

/// An explanation as the JSON object of "explanation" (docs/graph.md, "Explanations"), as
/// dump(2) writes it at depth 0: {"set", "inequality", "coordinate", "face", "from_ref",
/// "to_ref", "time", "forever", "margin", "cover_loss", "hint"}.
std::string explanation_json(const reach::Explanation& e);

}  // namespace switchyard::graph
