#pragma once
// Internal: text labels placed so that no two overlap and none covers the legend, each as
// near its requested place and on as little ink as the free spots allow.

#include <vector>

#include "ink_map.hpp"

namespace switchyard::render::detail {

struct LabelRequest {
  Rect box;              ///< where the author asked for it
  double px = 0, py = 0;  ///< the point it labels (a leader line joins it to a moved label)
};

/// The boxes, in the order asked. A label keeps its requested box when that overlaps no
/// earlier label and no obstacle; otherwise it takes, among nearby boxes of the same size
/// that overlap neither and lie inside `area`, the one with the least ink plus distance. When
/// no such box exists it keeps the requested one.
std::vector<Rect> place_labels(const std::vector<LabelRequest>& labels, const std::vector<Rect>& obstacles,
                               const Rect& area, const InkMap& ink);

/// Whether a label at `box` is far enough from the point it labels to need a leader line.
bool needs_leader(const Rect& box, double px, double py);

}  // namespace switchyard::render::detail
