#pragma once
// Support functions h_S(d) = max_{x in S} d . x.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

namespace switchyard {

// Every function here requires d.size() == the set's dimension and d finite (checked:
// std::invalid_argument otherwise, also for support_upper_unguarded; support and support_upper
// check d only when their value is not finite, which a non-finite d always makes it: no cost
// on the common path).

/// h_Z(d) = d . c + sum_j |d . g_j|, in double (rounded to nearest); std::invalid_argument when
/// the value is NaN (terms overflowing to +inf and -inf). No allocation.
double support(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);
/// An upper bound of h_Z(d) in exact arithmetic (computed with upward rounding).
double support_upper(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);
/// support_upper for a caller that has set upward rounding already (inside a RoundUpward
/// guard: a precondition, not checked; in another mode the result is not a bound). The same
/// bits, without the two rounding-mode switches per call, which cost as much as the sums for the
/// small sets of a loop over many samples and directions.
double support_upper_unguarded(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);
/// support_upper(z, e_m) into upper(m) and support_upper(z, −e_m) into lower_neg(m), for every
/// coordinate m, in one pass over the generators (the same values: the interval hull's ends,
/// [−lower_neg, upper], rounded outward). upper and lower_neg must have z.dim() entries.
void axis_supports_upper(const Zonotope& z, double* upper, double* lower_neg);
/// A lower bound of h_Z(d) in exact arithmetic.
double support_lower(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);
/// A point of Z where d . x = h_Z(d): c + sum_j sign(d . g_j) g_j (ties take +1).
Eigen::VectorXd support_point(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);

/// h_B(d) = sum_i (d_i > 0 ? d_i u_i : d_i l_i); +inf when unbounded in direction d.
double support(const Box& b, const Eigen::Ref<const Eigen::VectorXd>& d);
/// h_B(d) = d . c + r ||d||_2 in double; std::invalid_argument when the value is NaN (overflow).
double support(const Ball& b, const Eigen::Ref<const Eigen::VectorXd>& d);

}  // namespace switchyard
