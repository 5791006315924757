#pragma once
// Writing figures: PNG, SVG and PDF from the same drawing code, byte-for-byte deterministic
// (fixed PDF creation date, SVG ids renumbered in document order).

#include <filesystem>
#include <string>

#include <switchyard/render/figure.hpp>
#include <switchyard/render/image.hpp>

namespace switchyard::render {

enum class Format { Png, Svg, Pdf };

struct SaveOptions {
  double dpi = 144.0;         ///< PNG resolution
  double raster_dpi = 150.0;  ///< resolution of 3-D scenes embedded in SVG and PDF
};

/// The format of a path from its extension (.png, .svg, .pdf, any case); throws
/// std::invalid_argument for any other extension.
Format format_of(const std::filesystem::path& path);

/// The file contents of the figure in the given format.
std::string render_bytes(const Figure& fig, Format format, const SaveOptions& opt = {});

/// Write the figure to `path`, format by extension. Writes a temporary file beside it and
/// renames it, so no partial file is left; throws std::runtime_error on I/O failure.
void save(const Figure& fig, const std::filesystem::path& path, const SaveOptions& opt = {});

/// The figure as pixels at `dpi` (72 = one pixel per point).
Image rasterize(const Figure& fig, double dpi = 72.0);

}  // namespace switchyard::render
