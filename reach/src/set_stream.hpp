#pragma once
// A tube's sets sample after sample, in reused storage (internal to reach).

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach::detail {

/// The point sets Z(t_s) (segments = false) or segment sets of a tube, the same zonotopes as
/// ModeTube::point_set(s) / segment_set(s) (the same expressions, bit for bit: a test compares
/// them), built in storage reused from one sample to the next. The streamed rows of a split
/// table visit every sample of a tube made for it, where allocating per sample (point_set)
/// would cost more than the sets' arithmetic.
class SetStream {
 public:
  SetStream(const ModeTube& tube, bool segments);
  /// The set at sample s (segment s: s + 1 < tube.size()); valid until the next call.
  const Zonotope& at(std::size_t s);

 private:
  void mul_generators(const Eigen::Ref<const Eigen::MatrixXd>& P, Eigen::Ref<Eigen::MatrixXd> out) const;
  const ModeTube& tube_;
  bool segments_;
  std::vector<Eigen::Index> single_;  // per Y0 generator: its only non-zero row (empty: not all have one)
  Eigen::VectorXd y0abs_, c_, prod_, box_, mag_, mag1_;
  Eigen::MatrixXd G_, pm_, pd_;
  Zonotope z_;
};

}  // namespace switchyard::reach::detail
