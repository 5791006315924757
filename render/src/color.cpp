#include <switchyard/render/color.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace switchyard::render {

Color rgb(std::uint32_t hex) {
  return Color{static_cast<double>((hex >> 16) & 0xFFu) / 255.0,
               static_cast<double>((hex >> 8) & 0xFFu) / 255.0,
               static_cast<double>(hex & 0xFFu) / 255.0, 1.0};
}

Color parse_color(std::string_view hex) {
  const auto bad = [&] {
    return std::invalid_argument("parse_color: expected \"#rrggbb\" or \"#rrggbbaa\", got \"" +
                                 std::string(hex) + "\"");
  };
  if ((hex.size() != 7 && hex.size() != 9) || hex[0] != '#') throw bad();
  std::uint32_t v = 0;
  for (std::size_t i = 1; i < hex.size(); ++i) {
    const char c = hex[i];
    std::uint32_t d = 0;
    if (c >= '0' && c <= '9') d = static_cast<std::uint32_t>(c - '0');
    else if (c >= 'a' && c <= 'f') d = static_cast<std::uint32_t>(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F') d = static_cast<std::uint32_t>(c - 'A' + 10);
    else throw bad();
    v = v * 16u + d;
  }
  if (hex.size() == 7) return rgb(v);
  Color c = rgb(v >> 8);
  c.a = static_cast<double>(v & 0xFFu) / 255.0;
  return c;
}

Color with_alpha(Color c, double a) {
  c.a = std::clamp(a, 0.0, 1.0);
  return c;
}

Color lighten(Color c, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return Color{c.r + (1.0 - c.r) * t, c.g + (1.0 - c.g) * t, c.b + (1.0 - c.b) * t, c.a};
}

double lightness(Color c) {
  const auto lin = [](double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double y = 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
  const double f = y > 216.0 / 24389.0 ? std::cbrt(y) : (24389.0 / 27.0 * y + 16.0) / 116.0;
  return 116.0 * f - 16.0;
}

namespace {
// Ordered so that neighbours differ by >= 12 L* (27.6, 70.6, 44.7, 56.8, 35.5, 69.8).
constexpr std::array<std::uint32_t, 6> kPalette{0x1f3b8c, 0xe69f00, 0xc0392b,
                                               0x4e9a06, 0x6a3d9a, 0x56b4e9};
}  // namespace

int palette_size() { return static_cast<int>(kPalette.size()); }

Color palette(int i) {
  const int n = palette_size();
  const int k = ((i % n) + n) % n;
  return rgb(kPalette[static_cast<std::size_t>(k)]);
}

}  // namespace switchyard::render
