#include <switchyard/render/style.hpp>

#include <array>
#include <utility>

namespace switchyard::render {

namespace {
constexpr std::array<Dash, 5> kDashes{Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted,
                                      Dash::LongDash};
constexpr std::array<Marker, 6> kMarkers{Marker::Circle, Marker::Square, Marker::Triangle,
                                         Marker::Diamond, Marker::Cross, Marker::Plus};
std::size_t cyc(int i, std::size_t n) {
  const int m = static_cast<int>(n);
  return static_cast<std::size_t>(((i % m) + m) % m);
}
}  // namespace

Style series_style(int i, std::string label) {
  Style s;
  s.line = palette(i);
  s.line_width = 1.4;
  s.dash = kDashes[cyc(i, kDashes.size())];
  s.marker = kMarkers[cyc(i, kMarkers.size())];
  s.marker_size = 4.5;
  s.label = std::move(label);
  return s;
}

Style set_style(int i, std::string label) {
  Style s;
  s.line = palette(i);
  s.fill = with_alpha(palette(i), 0.25);
  s.line_width = 1.1;
  s.dash = kDashes[cyc(i, kDashes.size())];
  s.label = std::move(label);
  return s;
}

Style with_label(Style s, std::string label) {
  s.label = std::move(label);
  return s;
}
Style with_dash(Style s, Dash d) {
  s.dash = d;
  return s;
}
Style with_marker(Style s, Marker m) {
  s.marker = m;
  return s;
}
Style with_line_width(Style s, double w) {
  s.line_width = w;
  return s;
}

}  // namespace switchyard::render
