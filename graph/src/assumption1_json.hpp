#pragma once
// The graph JSON's "modes" entry with its Assumption 1 result (internal to graph; kept apart
// from the writer in export.cpp so that the layout of the rest of the document is untouched).

#include <string>

#include <nlohmann/json.hpp>

#include <switchyard/reach/invariance.hpp>

namespace switchyard::graph::detail {

/// {"name": name, "assumption1": {"verdict", "references": {"lower", "upper", "boundary"} or
/// null when proven nowhere, "reason"}}; without "assumption1" when `a1` is null (a graph made
/// from pairs alone). Non-finite bounds (an unbounded R_i) are null, as elsewhere in the file.
nlohmann::ordered_json mode_entry_json(const std::string& name, const reach::InvarianceResult* a1);

}  // namespace switchyard::graph::detail
