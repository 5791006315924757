#pragma once
// Mode libraries: a set of control modes over one state space, read from and written to the
// TOML format of docs/mode-library-format.md.

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::graph {

/// Numerical settings of the analysis that a library file may carry (table [analysis]);
/// the command line can override each.
struct AnalysisSettings {
  reach::TubeOptions tube;                                       ///< step, horizon, max_order
  double pair_horizon = std::numeric_limits<double>::infinity();  ///< reach::PairOptions::horizon
  /// Beyond the paper: a non-product R^ij contributes the largest product box reach finds
  /// inside it as its own pair of submodes (transitions marked origin = product-cover).
  bool product_cover = false;
};

/// A collection of control modes Q = {q_1, ..., q_N} over one state space R^n.
/// Invariants after load_library (and required by save_library): at least one mode, mode names
/// unique and made of [A-Za-z0-9_], every mode passes reach::validate, all modes have the same
/// state names.
struct ModeLibrary {
  std::string name;         ///< optional, for reports
  std::string description;  ///< optional
  std::vector<std::string> states;  ///< n state coordinate names
  std::vector<reach::SetpointMode> modes;
  AnalysisSettings analysis;
  /// For the modes a file gives as a plant and a gain ([mode.plant]): mode name -> what the
  /// loader computed (model::LinearRegulator::report), for `switchyard check`. Not written by
  /// save_library, which writes the computed [mode.dynamics].
  std::map<std::string, std::string> derivations;

  std::vector<std::string> mode_names() const;
  /// Index of the mode with this name; std::invalid_argument listing the names otherwise.
  std::size_t index_of(std::string_view mode_name) const;
};

/// Limits of a library file, checked before the work (docs/mode-library-format.md, "Limits").
inline constexpr std::size_t kMaxLibraryBytes = std::size_t{256} << 20;  ///< file size
inline constexpr std::size_t kMaxNameLength = 128;                       ///< state and mode names

inline constexpr int kMinMaxOrder = 2;     ///< analysis.max_order range (reach needs >= 2)
inline constexpr int kMaxMaxOrder = 1000;

/// Whether `s` is a valid state or mode name: 1 to kMaxNameLength characters [A-Za-z0-9_].
bool valid_library_name(std::string_view s);
/// The settings' ranges: step and horizon finite and > 0, pair_horizon > 0 (inf allowed),
/// max_order in [kMinMaxOrder, kMaxMaxOrder]. Throws std::invalid_argument naming the setting.
void validate_analysis(const AnalysisSettings& settings);
/// What every mode of a library obeys, beyond reach::validate (which it runs): a valid name,
/// initial-set blocks of type box, ball or zonotope (a tube's initial error set is built from
/// these), and a tube within reach::TubeLimits under `settings` (reach::check_tube_limits),
/// so that a mode that loads is one whose tube is computed. load_library checks it for every
/// mode (with the file position), save_library before it writes. Throws std::invalid_argument.
void validate_library_mode(const reach::SetpointMode& mode, const AnalysisSettings& settings);

/// A malformed library file. what() is `file:line:column: field: what was expected`.
class LoadError : public std::invalid_argument {
 public:
  LoadError(std::string file, long line, long column, std::string field, std::string expected);
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  long column() const { return column_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string file_;
  long line_;
  long column_;
  std::string field_;
  std::string expected_;
};

/// Reads and validates a library file. Throws LoadError (also when the file cannot be read:
/// line and column are then 0).
ModeLibrary load_library(const std::filesystem::path& path);
/// The same from text; `source_name` stands for the file name in messages.
ModeLibrary load_library_from_string(std::string_view toml_text, std::string_view source_name = "<string>");

/// The library in the TOML format, every field explicit, loadable by load_library (round trip:
/// same modes, bit for bit). Throws std::invalid_argument when the library breaks an invariant
/// above (e.g. a mode fails reach::validate, a block type not allowed in constraints).
std::string library_to_toml(const ModeLibrary& library);
/// Writes library_to_toml to `path` through a temporary file in the same folder, renamed over
/// `path` on success: a reader never sees a partial file. Throws std::invalid_argument or
/// std::runtime_error (I/O).
void save_library(const ModeLibrary& library, const std::filesystem::path& path);

/// Writes `content` to `path` atomically (an OutputFile committed at once: temporary file +
/// rename, permissions of a replaced file kept). "-" means standard output. Throws OutputError
/// (output_file.hpp, a std::runtime_error) with the OS reason.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
/// The same for content that `write` streams (it must leave the stream good unless it failed).
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace switchyard::graph
