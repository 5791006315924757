#pragma once
// Text with a small TeX-like markup, measured and drawn by the render module itself (Cairo and
// the DejaVu fonts; no Pango needed).
//
// Markup:
//   p_x  p_{x,0}       subscript of one character (code point) or of a {group}
//   q^2  q_1^{12}      superscript; a sub- and superscript on the same base are stacked
//   \dot{p}_x  \dot p  a dot above (also \ddot, \bar, \hat, \vec); U+0307 / U+0308 combining
//                      dots after a letter are drawn the same way
//   \alpha ... \omega, \Gamma ... \Omega, \theta, \in, \times, \cap, \cup, \to, \infty, \pm,
//   \leq, \geq, \neq, \approx, \cdot, \subseteq       Unicode symbols
//   \{ \} \_ \^ \\  \,  literal characters ( \, is a thin space)
// Anything else is drawn literally (UTF-8).

#include <string>
#include <string_view>

namespace switchyard::render {

/// Where a text is placed relative to its anchor point.
enum class Anchor { Center, Left, Right, Top, Bottom, TopLeft, TopRight, BottomLeft, BottomRight };

/// Size of a laid-out text in points: width, height above and below the baseline.
struct TextExtent {
  double width = 0.0;
  double ascent = 0.0;
  double descent = 0.0;
};

/// Measure `markup` at `size_pt` points in `font_family` (default DejaVu Sans).
TextExtent measure_text(std::string_view markup, double size_pt,
                        std::string_view font_family = "DejaVu Sans");

/// The markup with the commands replaced by their characters and the script marks removed
/// ("q_1^{12}" -> "q112"); for places that need plain text (search, tooltips, file names).
std::string plain_text(std::string_view markup);

}  // namespace switchyard::render
