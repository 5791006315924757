#pragma once
// Equal-shaped matrices, one per sample of a reach tube, stored in one contiguous block.

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

namespace switchyard::reach {

/// A sequence of rows x cols matrices (Plain = Eigen::MatrixXd) or rows-vectors
/// (Plain = Eigen::VectorXd, cols = 1), read as Eigen maps. A tube has thousands of samples:
/// one heap block per sample cost as much time as the arithmetic and scattered the tube over
/// the heap. Appending may move the block (invalidating maps read before); reserve() first.
/// Copies share the block until one of them appends (copy on write): a tube that differs from
/// another only in its initial set (with_initial_base) shares all its samples.
template <class Plain>
class PerSample {
 public:
  using ConstMap = Eigen::Map<const Plain>;
  using MutableMap = Eigen::Map<Plain>;

  PerSample() = default;
  PerSample(Eigen::Index rows, Eigen::Index cols) : rows_(rows), cols_(cols) {
    if (rows < 0 || cols < 0 || (Plain::ColsAtCompileTime == 1 && cols != 1))
      throw std::invalid_argument("PerSample: expected rows, cols >= 0 (cols == 1 for vectors)");
  }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  void reserve(std::size_t n) { own().reserve(n * per()); }
  /// Gives back the reserved room when less than half of it is used (a tube stopped early).
  void release_unused() {
    if (data_ && 2 * data_->size() < data_->capacity()) own().shrink_to_fit();
  }

  ConstMap operator[](std::size_t s) const { return map(data_->data() + s * per()); }
  ConstMap at(std::size_t s) const {
    if (s >= count_) throw std::out_of_range("PerSample::at: no such sample");
    return (*this)[s];
  }
  ConstMap back() const { return (*this)[count_ - 1]; }

  /// Appends a copy of m (rows x cols).
  void push_back(const Eigen::Ref<const Plain>& m) {
    if (m.rows() != rows_ || m.cols() != cols_) throw std::invalid_argument("PerSample::push_back: shape mismatch");
    std::vector<double>& d = own();
    for (Eigen::Index j = 0; j < cols_; ++j) d.insert(d.end(), m.col(j).data(), m.col(j).data() + rows_);
    ++count_;
  }
  /// Appends a sample and returns it for writing (entries zero).
  MutableMap push_back_zero() {
    std::vector<double>& d = own();
    d.resize(d.size() + per(), 0.0);
    ++count_;
    return MutableMap(d.data() + (count_ - 1) * per(), rows_, cols_);
  }

 private:
  // The block, made this object's own first (a copy when shared).
  std::vector<double>& own() {
    if (!data_) {
      data_ = std::make_shared<std::vector<double>>();
    } else if (data_.use_count() > 1) {
      data_ = std::make_shared<std::vector<double>>(*data_);
    }
    return *data_;
  }
  std::size_t per() const { return static_cast<std::size_t>(rows_ * cols_); }
  ConstMap map(const double* p) const {
    if constexpr (Plain::ColsAtCompileTime == 1)
      return ConstMap(p, rows_);
    else
      return ConstMap(p, rows_, cols_);
  }
  Eigen::Index rows_ = 0;
  Eigen::Index cols_ = 0;
  std::size_t count_ = 0;
  std::shared_ptr<std::vector<double>> data_;
};

}  // namespace switchyard::reach
