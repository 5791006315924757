#pragma once
// `switchyard export`: guard tables for the on-line supervisor (docs/supervisor.md), in its
// own file so that main.cpp only registers it.

#include <functional>

#include <CLI/CLI.hpp>

namespace switchyard::cli {

struct ExportCommand {
  CLI::App* command = nullptr;
  std::function<int()> run;  ///< the exit code (0, 1 I/O, 2 usage, 3 invalid library)
};

/// Adds the subcommand to `app`; call run() when command->parsed().
ExportCommand add_export_command(CLI::App& app);

}  // namespace switchyard::cli
