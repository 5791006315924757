#pragma once
// The helicopter's automatic differentiation is the model module's (switchyard/model/dual.hpp):
// forward-mode duals over double and Interval, nested for Hessians, with outward-widened
// ad::sin / ad::cos for intervals.

#include <switchyard/model/dual.hpp>

namespace switchyard::helicopter {
namespace ad = switchyard::model::ad;
}  // namespace switchyard::helicopter
