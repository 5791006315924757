#pragma once
// switchyard::reach: closed-loop error dynamics, sound reach tubes, the consistency test
// S_i ⊆ Pre_i(S_j) (Definition 3), the sets R^ij, sweeps and simulation. See docs/reach.md.

#include <switchyard/reach/cancelled.hpp>
#include <switchyard/reach/expm.hpp>
#include <switchyard/reach/hurwitz.hpp>
#include <switchyard/reach/invariance.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/reach/simulate.hpp>
#include <switchyard/reach/sweep.hpp>
#include <switchyard/reach/tube_at_reference.hpp>
#include <switchyard/reach/tube_limits.hpp>
