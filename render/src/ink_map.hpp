#pragma once
// Internal: where a panel's data puts ink, for placing legends and labels off the data.

#include <vector>

namespace switchyard::render::detail {

/// An axis-aligned rectangle in device points (y down).
struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  /// Whether the two rectangles, each grown by `pad`, share interior points.
  bool overlaps(const Rect& o, double pad = 0.0) const {
    return x - pad < o.right() + pad && o.x - pad < right() + pad && y - pad < o.bottom() + pad &&
           o.y - pad < bottom() + pad;
  }
  bool inside(const Rect& o) const { return x >= o.x && y >= o.y && right() <= o.right() && bottom() <= o.bottom(); }
};

/// The coverage (0..1 per pixel of one point) that a panel's items leave on its plot area,
/// with a summed-area table so that the ink under any rectangle costs O(1). An empty map
/// reports no ink anywhere.
class InkMap {
 public:
  InkMap() = default;
  /// `coverage` is row-major, width x height pixels, pixel (0, 0) at device point (x0, y0).
  InkMap(int width, int height, double x0, double y0, const std::vector<double>& coverage);
  /// Total coverage of the pixels inside r (clipped to the map), in pixel units.
  double ink(const Rect& r) const;
  bool empty() const { return w_ == 0 || h_ == 0; }

 private:
  int w_ = 0, h_ = 0;
  double x0_ = 0.0, y0_ = 0.0;
  std::vector<double> sum_;  // (w_ + 1) x (h_ + 1), sum_[j][i] = coverage of pixels [0, i) x [0, j)
};

}  // namespace switchyard::render::detail
