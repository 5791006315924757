// What the subcommands share (cli.hpp).

#include "cli.hpp"

#include <unistd.h>

#include <cmath>
#include <iostream>

#include <switchyard/graph/explain_pair.hpp>
#include <switchyard/graph/store_codec.hpp>
#include <switchyard/reach/tube_limits.hpp>

namespace switchyard::cli {

namespace fs = std::filesystem;
namespace sg = switchyard::graph;

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}

void Progress::operator()(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  const int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
  std::lock_guard lock(mutex_);
  if (pct == last_) return;
  last_ = pct;
  const int bar = pct / 4;
  std::fprintf(stderr, "\r%s [%-25s] %3d%%", label_.c_str(), std::string(static_cast<std::size_t>(bar), '#').c_str(), pct);
  if (pct >= 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && last_ >= 0 && last_ < 100) std::fprintf(stderr, "\n");
}

namespace {

/// A CLI11 validator over the number a string holds; `ok` says whether it is accepted.
CLI::Validator number_validator(std::string name, std::string expected, bool (*ok)(double)) {
  return CLI::Validator(
      [expected, ok](std::string& s) -> std::string {
        std::size_t used = 0;
        double v = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != s.size()) return fmt::format("expected {}, found \"{}\"", expected, s.substr(0, 80));
        if (!ok(v)) return fmt::format("expected {}, found {}", expected, s.substr(0, 80));
        return {};
      },
      std::move(name));
}

}  // namespace

const CLI::Validator kFinite = number_validator("FINITE", "a finite number", [](double v) { return std::isfinite(v); });
const CLI::Validator kFinitePositive =
    number_validator("POSITIVE", "a finite number > 0", [](double v) { return std::isfinite(v) && v > 0; });
const CLI::Validator kPositiveOrInf = number_validator("POSITIVE|inf", "a number > 0 or inf", [](double v) { return v > 0; });

void AnalysisFlags::add(CLI::App* app) {
  app->add_option("--step", step, "tube sample spacing in seconds (default: the library's [analysis] step)")->check(kFinitePositive);
  app->add_option("--horizon", horizon, "tube horizon in seconds (default: the library's [analysis] horizon)")->check(kFinitePositive);
  app->add_option("--pair-horizon", pair_horizon, "latest entry time considered (default: the library's [analysis] pair_horizon)")
      ->check(kPositiveOrInf);
  app->add_option("--max-order", max_order, "zonotope order after reduction (default: the library's [analysis] max_order)")
      ->check(CLI::Range(sg::kMinMaxOrder, sg::kMaxMaxOrder));
  app->add_flag("--product-cover", product_cover,
                "beyond the paper: a non-product R^ij contributes a product box inside it as its own pair of submodes");
}

sg::AnalysisSettings AnalysisFlags::settings(const sg::ModeLibrary& lib) const {
  sg::AnalysisSettings s = lib.analysis;
  if (step) s.tube.step = *step;
  if (horizon) s.tube.horizon = *horizon;
  if (pair_horizon) s.pair_horizon = *pair_horizon;
  if (max_order) s.tube.max_order = *max_order;
  if (product_cover) s.product_cover = true;
  return s;
}

sg::BuildOptions AnalysisFlags::options(const sg::ModeLibrary& lib) const {
  const sg::AnalysisSettings s = settings(lib);
  std::vector<std::string> given;
  if (step) given.emplace_back("--step");
  if (horizon) given.emplace_back("--horizon");
  if (pair_horizon) given.emplace_back("--pair-horizon");
  if (max_order) given.emplace_back("--max-order");
  try {
    sg::validate_analysis(s);
    for (const auto& m : lib.modes) reach::check_tube_limits(m, s.tube);
  } catch (const std::invalid_argument& e) {
    if (given.empty()) throw ExitWith{kBadLibrary, e.what()};
    throw ExitWith{kUsage, fmt::format("{}: {}", fmt::join(given, ", "), e.what())};
  }
  return sg::BuildOptions::from(s);
}

sg::ModeLibrary load(const std::string& path) {
  try {
    return sg::load_library(path);
  } catch (const sg::LoadError& e) {
    throw ExitWith{kBadLibrary, e.what()};
  }
}

sg::BuiltGraph build(const sg::ModeLibrary& lib, const sg::BuildOptions& options) {
  sg::BuildOptions o = options;
  o.keep_pairs = false;  // the commands read the graph only
  Progress progress(fmt::format("analysing {} pairs", lib.modes.size() * lib.modes.size()));
  o.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
  sg::BuiltGraph g = sg::build_graph(lib, o);
  progress.finish();
  return g;
}

sg::ResultStore open_store(const std::string& path, const std::vector<std::string>& inputs, const Outputs& outputs, bool rebuild) {
  if (path.empty()) throw ExitWith{kUsage, "--store: an empty path"};
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (fs::weakly_canonical(in, ec) == fs::weakly_canonical(path, ec))
      throw ExitWith{kUsage, fmt::format("--store {} is the input {}", path, in)};
  }
  if (path == "-" || outputs.writes(path)) throw ExitWith{kUsage, fmt::format("--store {} is also an output", path)};
  try {
    sg::ResultStore::Options o;
    o.rebuild = rebuild;
    return sg::ResultStore(path, o);
  } catch (const sg::StoreError& e) {
    throw ExitWith{kBadStore, e.what()};
  }
}

sg::StoredBuild build_with_store(const sg::ModeLibrary& lib, const sg::BuildOptions& options, sg::ResultStore& store,
                                 const std::string& library_path) {
  sg::BuildOptions o = options;
  o.keep_pairs = false;
  Progress progress("analysing the pairs the store lacks");
  o.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
  std::error_code ec;
  const fs::path label = fs::weakly_canonical(library_path, ec);
  try {
    sg::StoredBuild b = sg::build_graph_with_store(lib, o, store, ec ? library_path : label.string());
    progress.finish();
    return b;
  } catch (const sg::StoreError& e) {
    throw ExitWith{kBadStore, e.what()};
  } catch (const sg::StoreFormatError& e) {
    throw ExitWith{kBadStore, fmt::format("store {}: {} (--rebuild-store replaces it)", store.path().string(), e.what())};
  }
}

std::uint32_t mode_index(const sg::ModeLibrary& lib, const std::string& name, const char* flag) {
  try {
    return static_cast<std::uint32_t>(lib.index_of(name));
  } catch (const std::invalid_argument& e) {
    throw ExitWith{kUsage, fmt::format("{}: {}", flag, e.what())};
  }
}

std::optional<Eigen::VectorXd> as_vector(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

sg::OutputFile* Outputs::add(std::string_view flag, const std::optional<std::string>& given) {
  if (!given) return nullptr;
  const std::string& path = *given;
  if (path.empty()) throw ExitWith{kUsage, fmt::format("{}: an empty output path", flag)};
  for (const auto& [other_flag, other] : files_) {
    std::error_code ec;
    const bool same = path == "-" ? other->path() == "-"
                                  : other->path() != "-" && fs::weakly_canonical(path, ec) == fs::weakly_canonical(other->path(), ec);
    if (same) throw ExitWith{kUsage, fmt::format("{} and {} name the same output {}", other_flag, flag, path)};
  }
  try {
    files_.emplace_back(std::string(flag), std::make_unique<sg::OutputFile>(path, inputs_));
  } catch (const sg::OutputError& e) {
    throw ExitWith{e.refused() ? kUsage : kInternal, fmt::format("{}: {}", flag, e.what())};
  }
  return files_.back().second.get();
}

bool Outputs::writes(const fs::path& path) const {
  std::error_code ec;
  for (const auto& f : files_)
    if (f.second->path() != "-" && fs::weakly_canonical(f.second->path(), ec) == fs::weakly_canonical(path, ec)) return true;
  return false;
}

bool Outputs::any_stdout() const {
  for (const auto& f : files_)
    if (f.second->is_stdout()) return true;
  return false;
}

void Outputs::write(sg::OutputFile* file, std::string_view content) {
  if (file != nullptr) file->stream().write(content.data(), static_cast<std::streamsize>(content.size()));
}

void Outputs::commit() {
  try {
    for (auto& f : files_) f.second->finish();
    for (auto& f : files_) f.second->commit();
  } catch (const sg::OutputError& e) {
    throw ExitWith{kInternal, e.what()};
  }
}

std::string g6(const Eigen::VectorXd& v) { return graph::format_vector_g6(v); }

std::string g6(const Box& b) { return graph::format_box_g6(b); }

}  // namespace switchyard::cli
