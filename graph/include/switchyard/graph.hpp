#pragma once
// switchyard::graph: mode libraries (TOML), Algorithm 1 (the consistent control mode graph),
// plans, plan execution, JSON/DOT export and synthetic libraries. See docs/graph.md.

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/execute.hpp>
#include <switchyard/graph/export.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/graph/synth.hpp>
