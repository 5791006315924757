#include <switchyard/render/image.hpp>

#include <fmt/format.h>

#include <stdexcept>

namespace switchyard::render {

Color Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::out_of_range(fmt::format("Image::at: ({}, {}) outside {} x {}", x, y, width, height));
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  return Color{rgba[i] / 255.0, rgba[i + 1] / 255.0, rgba[i + 2] / 255.0, rgba[i + 3] / 255.0};
}

}  // namespace switchyard::render
