#include <switchyard/sets/product_set.hpp>

#include "check.hpp"

namespace switchyard {

Eigen::Index dim(const ProductSet::Block& b) {
  return std::visit([](const auto& s) { return s.dim(); }, b);
}

ProductSet::ProductSet(Eigen::Index dim) : dim_(dim) {
  detail::require_positive_dim(dim, "ProductSet");
  used_.assign(static_cast<std::size_t>(dim), false);
}

ProductSet& ProductSet::add(std::vector<Eigen::Index> coords, Block set) {
  if (coords.empty()) detail::fail("ProductSet::add: expected a non-empty list of coordinates");
  detail::require_same_dim(static_cast<Eigen::Index>(coords.size()), switchyard::dim(set),
                           "ProductSet::add: the set's dimension vs the number of coordinates");
  std::vector<bool> mine(used_.size(), false);
  for (Eigen::Index c : coords) {
    if (c < 0 || c >= dim_) detail::fail(fmt::format("ProductSet::add: coordinate {} not in [0, {})", c, dim_));
    const auto u = static_cast<std::size_t>(c);
    if (used_[u] || mine[u]) detail::fail(fmt::format("ProductSet::add: coordinate {} is already in a block", c));
    mine[u] = true;
  }
  for (Eigen::Index c : coords) used_[static_cast<std::size_t>(c)] = true;
  blocks_.push_back(Entry{std::move(coords), std::move(set)});
  return *this;
}

}  // namespace switchyard
