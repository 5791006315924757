#pragma once
// What the subcommands of the `switchyard` command line share: exit codes, messages, progress,
// the analysis flags, loading, and the all-or-nothing outputs of a command.
//
// Exit codes: 0 success; 1 internal or I/O error; 2 usage error (a flag's value, a refused
// output path); 3 invalid mode library; 4 no plan exists; 5 a given reference was rejected;
// 6 a simulated run failed (missed a switch or violated a constraint); 7 the result store is
// unusable (not a switchyard store, another format version, or corrupt).

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <fmt/format.h>

#include <switchyard/graph.hpp>
#include <switchyard/graph/output_file.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/stored_build.hpp>

namespace switchyard::cli {

enum Exit : int { kOk = 0, kInternal = 1, kUsage = 2, kBadLibrary = 3, kNoPlan = 4, kBadReference = 5, kRunFailed = 6, kBadStore = 7 };

/// Thrown by a command to end with this exit code and message (printed as "switchyard: ...").
struct ExitWith {
  int code;
  std::string message;
};

/// Human-readable output goes to stdout unless a machine-readable output does ("-").
struct Out {
  bool to_stderr = false;
  template <class... A>
  void operator()(fmt::format_string<A...> f, A&&... a) const {
    const std::string s = fmt::format(f, std::forward<A>(a)...);
    std::fwrite(s.data(), 1, s.size(), to_stderr ? stderr : stdout);
  }
};

/// A progress bar on stderr, drawn only when stderr is a terminal. Thread-safe.
class Progress {
 public:
  explicit Progress(std::string label);
  void operator()(std::size_t done, std::size_t total);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  std::mutex mutex_;
  int last_ = -1;
};

/// Validators for CLI11 options: a finite number; a finite number > 0; a number > 0 or inf.
extern const CLI::Validator kFinite;
extern const CLI::Validator kFinitePositive;
extern const CLI::Validator kPositiveOrInf;

/// The flags that override a library's [analysis] settings.
struct AnalysisFlags {
  std::optional<double> step, horizon, pair_horizon;
  std::optional<int> max_order;
  bool product_cover = false;
  void add(CLI::App* app);
  /// The library's settings with the flags applied.
  graph::AnalysisSettings settings(const graph::ModeLibrary& lib) const;
  /// The settings, checked as the loader checks the file's (graph::validate_analysis and
  /// every mode's tube limits): a flag that makes them invalid ends with kUsage, naming it.
  graph::BuildOptions options(const graph::ModeLibrary& lib) const;
};

/// Loads a library; a malformed one ends with kBadLibrary and the loader's message.
graph::ModeLibrary load(const std::string& path);
/// Builds the graph with a progress bar.
graph::BuiltGraph build(const graph::ModeLibrary& lib, const graph::BuildOptions& options);

class Outputs;

/// Opens the result store of --store FILE (created when missing); an unusable store ends with
/// kBadStore, a path that is an input or an output of the command with kUsage.
graph::ResultStore open_store(const std::string& path, const std::vector<std::string>& inputs, const Outputs& outputs,
                              bool rebuild);
/// The root a store build of this library file records (its canonical path).
std::string store_root_label(const std::string& library_path);
/// Builds the graph through the store with a progress bar; store errors end with kBadStore.
/// `build` (default: build_graph_with_store) does the build, from the options with the progress
/// bar, the store and the root label.
using StoreBuildFn = std::function<graph::StoredBuild(const graph::BuildOptions&, graph::ResultStore&, const std::string&)>;
graph::StoredBuild build_with_store(const graph::ModeLibrary& lib, const graph::BuildOptions& options, graph::ResultStore& store,
                                    const std::string& library_path, const StoreBuildFn& build = {});
/// Numbers for a reader: a vector "[a, b]" and a box "[l, u] x ..." at %.6g (JSON keeps
/// round-trip precision; these are for messages only).
std::string g6(const Eigen::VectorXd& v);
std::string g6(const Box& b);

/// The index of the mode named by a flag; an unknown name ends with kUsage.
std::uint32_t mode_index(const graph::ModeLibrary& lib, const std::string& name, const char* flag);
/// A reference or state vector given on the command line (empty: none).
std::optional<Eigen::VectorXd> as_vector(const std::vector<double>& v);

/// The outputs of one command, all-or-nothing: each path is checked when added (before the
/// work: a refused path ends with kUsage), written to a temporary file, and renamed over its
/// target only by commit(), after every output was written. Destroying an uncommitted
/// Outputs removes the temporary files.
class Outputs {
 public:
  explicit Outputs(std::vector<std::filesystem::path> inputs) : inputs_(std::move(inputs)) {}
  /// The output of `flag` at `path`; nullptr when the flag was not given. An empty path is
  /// refused (kUsage).
  graph::OutputFile* add(std::string_view flag, const std::optional<std::string>& path);
  /// Whether some output goes to standard output (then the summary goes to stderr).
  bool any_stdout() const;
  /// Writes `content` to an output added before (nothing when `file` is nullptr).
  static void write(graph::OutputFile* file, std::string_view content);
  /// Finishes every output, then renames each over its target. I/O errors end with kInternal
  /// and the operating system's reason.
  void commit();
  /// Whether `path` names one of the outputs.
  bool writes(const std::filesystem::path& path) const;

 private:
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::pair<std::string, std::unique_ptr<graph::OutputFile>>> files_;
};

/// One subcommand: its CLI11 app (parsed() tells whether it was chosen) and what it runs.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_graph_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_simulate_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_synth_command(CLI::App& app);
Command add_check_command(CLI::App& app);
Command add_paper_command(CLI::App& app);
Command add_export_command(CLI::App& app);
Command add_plot_command(CLI::App& app);
Command add_store_command(CLI::App& app);
Command add_explain_command(CLI::App& app);

}  // namespace switchyard::cli
