#pragma once
// Helpers for the render tests: pixel lookup in data coordinates, colour comparison, and small
// independent parsers (XML well-formedness, PDF cross-reference table).

#include <switchyard/render.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace rt {

namespace r = switchyard::render;

/// The pixel (at `dpi`) where a data point of panel `panel` lands, computed here from the
/// panel's area and limits by the documented formula (not by the library's to_figure).
inline r::Color pixel_at(const r::Image& img, const r::PanelView& v, double x, double y, double dpi = 72.0) {
  const double X = v.area_x + (x - v.xlim.lo) / (v.xlim.hi - v.xlim.lo) * v.area_w;
  const double Y = v.area_y + (v.ylim.hi - y) / (v.ylim.hi - v.ylim.lo) * v.area_h;
  const double s = dpi / 72.0;
  return img.at(static_cast<int>(std::floor(X * s)), static_cast<int>(std::floor(Y * s)));
}

inline bool near(const r::Color& a, const r::Color& b, double tol = 0.04) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

inline std::string str(const r::Color& c) {
  std::string out(1, '(');
  out.append(std::to_string(c.r)).append(", ").append(std::to_string(c.g)).append(", ");
  out.append(std::to_string(c.b)).append(")");
  return out;
}

/// Checks that `s` is well-formed XML (one root, tags nest, attributes quoted); returns an
/// empty string or the first problem. Also counts start tags by name into `count_name`.
std::string xml_problem(const std::string& s, const std::string& count_name, int& count);

/// Structural PDF check: header, %%EOF, startxref -> "xref", every in-use xref entry points at
/// "N G obj" with the right N, the trailer names /Root. Returns empty or the first problem.
std::string pdf_problem(const std::string& pdf, int& objects);

}  // namespace rt
