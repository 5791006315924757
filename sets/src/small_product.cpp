#include <switchyard/sets/small_product.hpp>

#include "check.hpp"

#include <fmt/format.h>

namespace switchyard {

bool small_product(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                   Eigen::MatrixXd& out) {
  if (A.cols() != B.rows())
    detail::fail(fmt::format("small_product: A is {} x {} and B is {} x {} (expected A.cols() == B.rows())", A.rows(),
                             A.cols(), B.rows(), B.cols()));
  out.resize(A.rows(), B.cols());
  if (out.size() == 0) return true;
  if (A.cols() == 0) {
    out.setZero();
    return true;
  }
  // The kernel wants both operands contiguous (a Ref may have a larger outer stride).
  const bool a_contiguous = A.outerStride() == A.rows(), b_contiguous = B.outerStride() == B.rows();
  const Eigen::MatrixXd a_copy = a_contiguous ? Eigen::MatrixXd() : Eigen::MatrixXd(A);
  const Eigen::MatrixXd b_copy = b_contiguous ? Eigen::MatrixXd() : Eigen::MatrixXd(B);
  return detail::kernels::small_gemm(a_contiguous ? A.data() : a_copy.data(), A.rows(), A.cols(),
                                     b_contiguous ? B.data() : b_copy.data(), B.cols(), out.data());
}

}  // namespace switchyard
