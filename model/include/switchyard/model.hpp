#pragma once
// switchyard::model: from a plant and its controller to a SetpointMode (docs/modelling.md).

#include <switchyard/model/added_disturbance.hpp>
#include <switchyard/model/dual.hpp>
#include <switchyard/model/error_hull.hpp>
#include <switchyard/model/linear_plant.hpp>
#include <switchyard/model/lqr.hpp>
#include <switchyard/model/lyapunov.hpp>
#include <switchyard/model/nonlinear_plant.hpp>
#include <switchyard/model/plant_error.hpp>
#include <switchyard/model/pole_placement.hpp>
#include <switchyard/model/pole_placement_multi.hpp>
#include <switchyard/model/remainder_fixed_point.hpp>
