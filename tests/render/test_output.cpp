// Output formats: PNG/SVG/PDF parse, the bytes are stable, save() is atomic, files stay small.
#include "render_test_util.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace rt;
using Eigen::Vector2d;

namespace {

r::Figure sample_figure() {
  r::Figure f = r::make_figure(1, 2, 400, 200);
  f.title = "Sample";
  r::Axes& a = f.at(0, 0);
  a.xlabel = "p_x";
  a.ylabel = "\\dot{p}_x";
  a.grid = true;
  r::fill_polygon(a, {{0, 0}, {2, 0}, {1, 2}}, r::set_style(0, "triangle"));
  r::Style red;
  red.fill = r::Color{1, 0, 0, 1};
  red.line.a = 0.0;
  r::fill_polygon(a, {{2, 2}, {3, 2}, {3, 3}}, red);
  r::draw_box(a, Vector2d(-std::numeric_limits<double>::infinity(), 0.5), Vector2d(1, 1), r::set_style(1, "box"));
  r::Axes& b = f.at(0, 1);
  std::vector<double> xs, ys;
  for (int k = 0; k < 50; ++k) {
    xs.push_back(k * 0.1);
    ys.push_back(std::sin(k * 0.1));
  }
  r::plot_curve(b, xs, ys, r::series_style(0, "sin t"));
  r::arrow(b, Vector2d(1, 0), Vector2d(2, 0.5), r::Style{});
  return f;
}

r::Figure scene_fig() {
  r::Scene3D s;
  s.xlabel = "x";
  r::add_tube(s, {{0, 0, 0}, {1, 1, 1}, {2, 0, 1}}, r::palette(0), 3.0, "path");
  r::add_box(s, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.5), r::with_alpha(r::palette(1), 0.3));
  r::Figure f = r::make_figure(1, 2, 360, 180);
  r::show_scene(f.at(0, 0), s, r::Camera{-60, 25});
  r::show_scene(f.at(0, 1), s, r::Camera{30, 60});
  return f;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("PNG, SVG and PDF are well formed") {
  const r::Figure f = sample_figure();
  const std::string png = r::render_bytes(f, r::Format::Png);
  REQUIRE(png.size() > 8);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(png.find("IEND") != std::string::npos);

  const std::string svg = r::render_bytes(f, r::Format::Svg);
  int paths = 0;
  const std::string problem = xml_problem(svg, "path", paths);
  CHECK_MESSAGE(problem.empty(), problem);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("width=\"400pt\"") != std::string::npos);
  CHECK(paths > 20);
  CHECK(svg.find("rgb(100%,0%,0%)") != std::string::npos);  // the red triangle's fill

  const std::string pdf = r::render_bytes(f, r::Format::Pdf);
  int objects = 0;
  const std::string pp = pdf_problem(pdf, objects);
  CHECK_MESSAGE(pp.empty(), pp);
  CHECK(objects > 5);
  CHECK(pdf.find("/CreationDate (D:200103280000)") != std::string::npos);  // fixed, not the clock
  CHECK(pdf.find("/MediaBox [ 0 0 400 200 ]") != std::string::npos);

  // the checkers can fail
  int dummy = 0;
  CHECK_FALSE(xml_problem("<a><b></a></b>", "b", dummy).empty());
  CHECK_FALSE(xml_problem(svg.substr(0, svg.size() / 2), "path", dummy).empty());
  CHECK_FALSE(pdf_problem(pdf.substr(0, pdf.size() - 40), dummy).empty());
  std::string broken = pdf;
  broken.insert(100, "junk");
  CHECK_FALSE(pdf_problem(broken, dummy).empty());
}

TEST_CASE("the bytes are the same across runs, whatever was drawn before") {
  const r::Figure f = sample_figure();
  const r::Figure g = scene_fig();
  for (r::Format fmt : {r::Format::Png, r::Format::Svg, r::Format::Pdf}) {
    const std::string a = r::render_bytes(f, fmt);
    const std::string s1 = r::render_bytes(g, fmt);
    const std::string b = r::render_bytes(f, fmt);
    const std::string s2 = r::render_bytes(g, fmt);
    CHECK(a == b);
    CHECK(s1 == s2);
    CHECK(a != s1);
  }
}

TEST_CASE("the 3-D panel appears in every format") {
  const r::Figure g = scene_fig();
  const std::string svg = r::render_bytes(g, r::Format::Svg);
  int images = 0;
  CHECK(xml_problem(svg, "image", images).empty());
  CHECK(images == 2);
  const std::string pdf = r::render_bytes(g, r::Format::Pdf);
  CHECK(pdf.find("/Subtype /Image") != std::string::npos);
}

TEST_CASE("save picks the format by extension and leaves no partial file") {
  const std::filesystem::path dir = std::filesystem::path(SWITCHYARD_BINARY_DIR) / "render_test_out";
  std::filesystem::create_directories(dir);
  const r::Figure f = sample_figure();
  for (const char* name : {"a.png", "a.SVG", "a.pdf"}) {
    const auto p = dir / name;
    std::filesystem::remove(p);
    r::save(f, p);
    REQUIRE(std::filesystem::exists(p));
    CHECK_FALSE(std::filesystem::exists(std::filesystem::path(p.string() + ".tmp")));
    CHECK(slurp(p) == r::render_bytes(f, r::format_of(p)));
    CHECK(std::filesystem::file_size(p) < 300 * 1024);
  }
  CHECK(slurp(dir / "a.png").compare(0, 4, "\x89PNG") == 0);
  CHECK_THROWS_AS(r::save(f, dir / "a.jpg"), std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(dir / "a.jpg"));
  CHECK_THROWS_AS(r::save(f, dir / "no" / "such" / "dir" / "a.png"), std::runtime_error);
  CHECK_FALSE(std::filesystem::exists(dir / "no"));
}

TEST_CASE("figures stay under 300 KB") {
  const r::Figure f = sample_figure();
  const r::Figure g = scene_fig();
  for (r::Format fmt : {r::Format::Png, r::Format::Svg, r::Format::Pdf}) {
    CHECK(r::render_bytes(f, fmt).size() < 300 * 1024);
    CHECK(r::render_bytes(g, fmt).size() < 300 * 1024);
  }
}
