#include <switchyard/reach/tube_at_reference.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace switchyard::reach {

namespace {

// z ⊕ {M d}: the centre moves by mid d; rad |d| (an upper bound of the interval part, rounded
// up by nextafter) becomes one axis generator per coordinate where it is non-zero.
Zonotope add_map(const Zonotope& z, const MatrixEnclosure& M, const Eigen::VectorXd& d) {
  const Eigen::VectorXd c = z.center() + M.mid * d;
  const Eigen::VectorXd rad = M.rad * d.cwiseAbs();
  std::vector<Eigen::Index> nz;
  for (Eigen::Index i = 0; i < rad.size(); ++i) {
    if (rad(i) > 0.0) nz.push_back(i);
  }
  Eigen::MatrixXd G(z.dim(), z.num_generators() + static_cast<Eigen::Index>(nz.size()));
  G.leftCols(z.num_generators()) = z.generators();
  Eigen::Index col = z.num_generators();
  for (Eigen::Index i : nz) {
    G.col(col).setZero();
    G(i, col) = std::nextafter(rad(i), std::numeric_limits<double>::infinity());
    ++col;
  }
  return Zonotope(c, G);
}

Eigen::VectorXd offset(const ModeTube& tube, const Eigen::VectorXd& r, const char* who) {
  if (r.size() != tube.m) throw std::invalid_argument(fmt::format("{}: expected a reference of {} components, found {}", who, tube.m, r.size()));
  return r - tube.reference_origin;
}

}  // namespace

Zonotope state_set_at(const ModeTube& tube, std::size_t sample, const Eigen::VectorXd& r) {
  if (sample >= tube.size()) throw std::invalid_argument(fmt::format("state_set_at: sample {} outside [0, {})", sample, tube.size()));
  return add_map(tube.point_set(sample), tube.point_map(sample), offset(tube, r, "state_set_at"));
}

Zonotope segment_set_at(const ModeTube& tube, std::size_t sample, const Eigen::VectorXd& r) {
  if (sample + 1 >= tube.size())
    throw std::invalid_argument(fmt::format("segment_set_at: segment {} outside [0, {})", sample, tube.size() - 1));
  return add_map(tube.segment_set(sample), tube.segment_map(sample), offset(tube, r, "segment_set_at"));
}

}  // namespace switchyard::reach
