#pragma once
// A plain RGBA raster, the result of rasterize() and render_scene().

#include <cstdint>
#include <vector>

#include <switchyard/render/color.hpp>

namespace switchyard::render {

/// Row-major, top row first, 4 bytes per pixel: straight (not premultiplied) R, G, B, A.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  /// The pixel at column x, row y (0, 0 = top left); throws std::out_of_range outside.
  Color at(int x, int y) const;
};

}  // namespace switchyard::render
