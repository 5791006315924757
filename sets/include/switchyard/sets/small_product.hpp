#pragma once
// Products of small dense matrices with a fixed summation order, for sound numerics.

#include <Eigen/Core>

namespace switchyard {

/// out = A B for the small dense matrices of reachability loops (dimensions up to a few dozen),
/// in the caller's rounding mode. Every entry sums its products in the order l = 0, 1, ... (as
/// Eigen's coefficient-based lazyProduct does; the values agree up to the sign of zero
/// entries), so inside a RoundUpward guard the product of nonnegative matrices is an upper
/// bound of the exact one, and the bits are the same on every x86-64 (AVX is used when the
/// machine has it, without fused multiply-add). out is resized to A.rows() x B.cols() and must
/// not alias A or B (checked: std::invalid_argument). Returns whether every entry of out is finite. Throws
/// std::invalid_argument when A.cols() != B.rows().
bool small_product(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                   Eigen::MatrixXd& out);

}  // namespace switchyard
