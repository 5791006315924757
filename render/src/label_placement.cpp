#include "label_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace switchyard::render::detail {
namespace {

constexpr double kPadding = 1.0;  // points kept free around every label

// Distance from (px, py) to the nearest point of r.
double distance_to(const Rect& r, double px, double py) {
  const double dx = std::max({r.x - px, 0.0, px - r.right()});
  const double dy = std::max({r.y - py, 0.0, py - r.bottom()});
  return std::hypot(dx, dy);
}

bool is_free(const Rect& r, const std::vector<Rect>& taken) {
  return std::none_of(taken.begin(), taken.end(), [&](const Rect& t) { return r.overlaps(t, kPadding); });
}

// Boxes of the label's size around its point: the eight anchors next to it, then shifts of the
// requested box outward in eight directions, by steps of the label's height.
std::vector<Rect> candidates(const LabelRequest& l) {
  const double w = l.box.w, h = l.box.h, g = 2.0;
  std::vector<Rect> out;
  const double xs[3] = {l.px - w - g, l.px - 0.5 * w, l.px + g};
  const double ys[3] = {l.py - h - g, l.py - 0.5 * h, l.py + g};
  for (double y : ys)
    for (double x : xs) out.push_back(Rect{x, y, w, h});
  const double step = h + 2.0 * kPadding;
  for (int k = 1; k <= 10; ++k) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const double sx = dx * k * std::max(step, 0.5 * w), sy = dy * k * step;
        out.push_back(Rect{l.box.x + sx, l.box.y + sy, w, h});
      }
  }
  return out;
}

}  // namespace

std::vector<Rect> place_labels(const std::vector<LabelRequest>& labels, const std::vector<Rect>& obstacles,
                               const Rect& area, const InkMap& ink) {
  std::vector<Rect> taken = obstacles;
  std::vector<Rect> out;
  out.reserve(labels.size());
  for (const LabelRequest& l : labels) {
    Rect pick = l.box;
    if (!is_free(l.box, taken)) {
      double best = std::numeric_limits<double>::infinity();
      for (const Rect& c : candidates(l)) {
        if (!c.inside(area) || !is_free(c, taken)) continue;
        // mean coverage under the label (0..1) plus a tenth per label height moved
        const double cost = ink.ink(c) / std::max(1.0, c.w * c.h) + 0.1 * distance_to(c, l.px, l.py) / std::max(1.0, c.h);
        if (cost < best) {
          best = cost;
          pick = c;
        }
      }
    }
    taken.push_back(pick);
    out.push_back(pick);
  }
  return out;
}

bool needs_leader(const Rect& box, double px, double py) { return distance_to(box, px, py) > 0.6 * box.h; }

}  // namespace switchyard::render::detail
