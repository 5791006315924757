#include <switchyard/render/output.hpp>

#include "figure_internal.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace switchyard::render {

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t st, const char* what) {
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("render: {} failed: {}", what, cairo_status_to_string(st)));
}

int pixels(double pt, double dpi) { return std::max(1, static_cast<int>(std::lround(pt * dpi / 72.0))); }

/// Draw into a fresh cairo_t on `surface`; destroys the context, checks for errors.
void draw_on(cairo_surface_t* surface, const Figure& fig, double scale, double px_per_pt) {
  cairo_t* cr = cairo_create(surface);
  try {
    cairo_scale(cr, scale, scale);
    detail::draw_figure(cr, fig, px_per_pt);
  } catch (...) {
    cairo_destroy(cr);
    throw;
  }
  const cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  check(st, "drawing");
}

void validate(const Figure& fig) {
  if (fig.panels.size() != static_cast<std::size_t>(fig.rows) * static_cast<std::size_t>(fig.cols) || fig.rows < 1 ||
      fig.cols < 1)
    throw std::invalid_argument(fmt::format("render: expected rows x cols = {} x {} panels, got {}", fig.rows,
                                            fig.cols, fig.panels.size()));
  if (!(fig.width > 0.0) || !(fig.height > 0.0))
    throw std::invalid_argument("render: expected a positive figure size");
}

/// Cairo numbers some SVG ids with process-wide counters (surfaces, images): renumber them in
/// order of first appearance so that the bytes do not depend on what was drawn before.
std::string stable_svg_ids(const std::string& svg) {
  // A hand-written scan rather than std::regex: GCC 12 reports a false -Wmaybe-uninitialized
  // inside <regex> under the sanitizer build, and the pattern is a fixed word plus digits.
  static constexpr std::array<std::string_view, 3> kWords{"surface", "image", "source"};
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  std::map<std::string_view, std::map<std::string, int>> ids;
  std::string out;
  out.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    bool replaced = false;
    for (const std::string_view word : kWords) {
      if (svg.compare(i, word.size(), word) != 0) continue;
      std::size_t end = i + word.size();
      while (end < svg.size() && is_digit(svg[end])) ++end;
      if (end == i + word.size()) continue;  // the word without a number is left as it is
      auto& table = ids[word];
      const std::string number = svg.substr(i + word.size(), end - i - word.size());
      const auto [pos, inserted] = table.emplace(number, static_cast<int>(table.size()) + 1);
      out += word;
      out += std::to_string(pos->second);
      i = end;
      replaced = true;
      break;
    }
    if (!replaced) out += svg[i++];
  }
  return out;
}

}  // namespace

Format format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return Format::Png;
  if (ext == ".svg") return Format::Svg;
  if (ext == ".pdf") return Format::Pdf;
  throw std::invalid_argument(
      fmt::format("render: expected a file name ending in .png, .svg or .pdf, got \"{}\"", path.string()));
}

std::string render_bytes(const Figure& fig, Format format, const SaveOptions& opt) {
  validate(fig);
  std::string out;
  switch (format) {
    case Format::Png: {
      if (!(opt.dpi > 0.0)) throw std::invalid_argument("render: expected dpi > 0");
      cairo_surface_t* s =
          cairo_image_surface_create(CAIRO_FORMAT_ARGB32, pixels(fig.width, opt.dpi), pixels(fig.height, opt.dpi));
      try {
        check(cairo_surface_status(s), "creating the PNG surface");
        draw_on(s, fig, opt.dpi / 72.0, opt.dpi / 72.0);
        check(cairo_surface_write_to_png_stream(s, append, &out), "writing PNG");
      } catch (...) {
        cairo_surface_destroy(s);
        throw;
      }
      cairo_surface_destroy(s);
      break;
    }
    case Format::Svg: {
      cairo_surface_t* s = cairo_svg_surface_create_for_stream(append, &out, fig.width, fig.height);
      try {
        check(cairo_surface_status(s), "creating the SVG surface");
        cairo_svg_surface_set_document_unit(s, CAIRO_SVG_UNIT_PT);
        draw_on(s, fig, 1.0, opt.raster_dpi / 72.0);
        cairo_surface_finish(s);
        check(cairo_surface_status(s), "writing SVG");
      } catch (...) {
        cairo_surface_destroy(s);
        throw;
      }
      cairo_surface_destroy(s);
      out = stable_svg_ids(out);
      break;
    }
    case Format::Pdf: {
      cairo_surface_t* s = cairo_pdf_surface_create_for_stream(append, &out, fig.width, fig.height);
      try {
        check(cairo_surface_status(s), "creating the PDF surface");
        // A fixed date: cairo would write the current time, and the bytes would change.
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, "2001-03-28T00:00:00");
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "switchyard render");
        if (!fig.title.empty()) cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, fig.title.c_str());
        draw_on(s, fig, 1.0, opt.raster_dpi / 72.0);
        cairo_surface_finish(s);
        check(cairo_surface_status(s), "writing PDF");
      } catch (...) {
        cairo_surface_destroy(s);
        throw;
      }
      cairo_surface_destroy(s);
      // cairo 1.16 writes the date without the "D:" prefix of the PDF date syntax; rewrite it in
      // place with the same length (seconds dropped), so the cross-reference offsets stay valid.
      const std::string written = "/CreationDate (20010328000000)";
      const std::string fixed = "/CreationDate (D:200103280000)";
      static_assert(sizeof("/CreationDate (20010328000000)") == sizeof("/CreationDate (D:200103280000)"));
      if (const std::size_t at = out.find(written); at != std::string::npos) out.replace(at, written.size(), fixed);
      break;
    }
  }
  return out;
}

void save(const Figure& fig, const std::filesystem::path& path, const SaveOptions& opt) {
  const Format f = format_of(path);
  const std::string bytes = render_bytes(fig, f, opt);
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw std::runtime_error(fmt::format("render: cannot write \"{}\"", tmp.string()));
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    os.close();
    if (!os) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format("render: writing \"{}\" failed", tmp.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    throw std::runtime_error(fmt::format("render: cannot rename \"{}\" to \"{}\": {}", tmp.string(), path.string(),
                                         ec.message()));
  }
}

Image rasterize(const Figure& fig, double dpi) {
  validate(fig);
  if (!(dpi > 0.0)) throw std::invalid_argument("rasterize: expected dpi > 0");
  const int w = pixels(fig.width, dpi), h = pixels(fig.height, dpi);
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  try {
    check(cairo_surface_status(s), "creating the raster surface");
    draw_on(s, fig, dpi / 72.0, dpi / 72.0);
  } catch (...) {
    cairo_surface_destroy(s);
    throw;
  }
  cairo_surface_flush(s);
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint32_t px = 0;
      std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
      const std::uint32_t a = px >> 24;
      std::uint32_t c[3] = {(px >> 16) & 0xFFu, (px >> 8) & 0xFFu, px & 0xFFu};
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 4;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = a == 0 ? 0u : std::min(255u, (c[k] * 255u + a / 2) / a);
        img.rgba[i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v);
      }
      img.rgba[i + 3] = static_cast<std::uint8_t>(a);
    }
  }
  cairo_surface_destroy(s);
  return img;
}

}  // namespace switchyard::render
