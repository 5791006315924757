#pragma once
// switchyard::sets: intervals, boxes, zonotopes, balls, H-polytopes, products; operations and
// containment with tri-state verdicts. See docs/sets.md.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/ball_approximation.hpp>
#include <switchyard/sets/boundary.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/cartesian_product.hpp>
#include <switchyard/sets/containment.hpp>
#include <switchyard/sets/convex_hull.hpp>
#include <switchyard/sets/conversions.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/interval_hull.hpp>
#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/linear_map.hpp>
#include <switchyard/sets/minkowski_sum.hpp>
#include <switchyard/sets/product_set.hpp>
#include <switchyard/sets/pontryagin_difference.hpp>
#include <switchyard/sets/project.hpp>
#include <switchyard/sets/reduce_order.hpp>
#include <switchyard/sets/small_product.hpp>
#include <switchyard/sets/support.hpp>
#include <switchyard/sets/vertices.hpp>
#include <switchyard/sets/zonotope.hpp>
