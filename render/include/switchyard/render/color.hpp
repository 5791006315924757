#pragma once
// Colours and the greyscale-safe palette of the render module.

#include <cstdint>
#include <string_view>

namespace switchyard::render {

/// An sRGB colour with straight (not premultiplied) alpha, each channel in [0, 1].
struct Color {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;

  friend bool operator==(const Color&, const Color&) = default;
};

/// Colour from 0xRRGGBB, opaque.
Color rgb(std::uint32_t hex);
/// Colour from "#rrggbb" or "#rrggbbaa"; throws std::invalid_argument otherwise.
Color parse_color(std::string_view hex);
/// The same colour with alpha `a` (clamped to [0, 1]).
Color with_alpha(Color c, double a);
/// Blend towards white by `t` in [0, 1] (t = 1 gives white); alpha is kept.
Color lighten(Color c, double t);
/// CIE L* lightness in [0, 100] of the opaque colour (what survives greyscale printing).
double lightness(Color c);

inline constexpr Color black{0.0, 0.0, 0.0, 1.0};
inline constexpr Color white{1.0, 1.0, 1.0, 1.0};
inline constexpr Color transparent{0.0, 0.0, 0.0, 0.0};

/// The i-th colour of the series palette (cycles after palette_size()). Consecutive colours
/// differ in lightness by at least 12 L* units, so they stay apart in greyscale; the styles of
/// style.hpp add a dash pattern and a marker on top.
Color palette(int i);
int palette_size();

}  // namespace switchyard::render
