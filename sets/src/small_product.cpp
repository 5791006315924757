#include <switchyard/sets/small_product.hpp>

#include "check.hpp"

#include <fmt/format.h>

#include <cstdint>

namespace switchyard {

bool small_product(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                   Eigen::MatrixXd& out) {
  if (A.cols() != B.rows())
    detail::fail(fmt::format("small_product: A is {} x {} and B is {} x {} (expected A.cols() == B.rows())", A.rows(),
                             A.cols(), B.rows(), B.cols()));
  // out must not alias A or B (its resize would free their storage, the kernel would read
  // what it writes).
  const auto overlaps = [&](const Eigen::Ref<const Eigen::MatrixXd>& X) {
    if (X.size() == 0 || out.size() == 0) return false;
    const auto addr = [](const double* p) { return reinterpret_cast<std::uintptr_t>(p); };
    const std::uintptr_t x0 = addr(X.data());
    const std::uintptr_t x1 = addr(X.data() + X.outerStride() * (X.cols() - 1) + X.rows());
    const std::uintptr_t o0 = addr(out.data()), o1 = addr(out.data() + out.size());
    return x0 < o1 && o0 < x1;
  };
  if (overlaps(A) || overlaps(B)) detail::fail("small_product: out must not alias A or B");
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
