#pragma once
// The helicopter's four modes as a graph::ModeLibrary, and the file apps/helicopter/helicopter.toml
// (regenerate with `switchyard_helicopter_tool write-library`, see docs/helicopter.md).

#include <filesystem>
#include <vector>

#include <switchyard/graph/library.hpp>
#include <switchyard/helicopter/modes.hpp>

namespace switchyard::helicopter {

/// The library of the built modes (hover, cruise, ascend, descend), with the tube settings
/// the remainder fixed point was verified with. Throws std::invalid_argument when a mode has
/// no proven fixed point (its disturbance bound would be unsound).
graph::ModeLibrary helicopter_library(const std::vector<HelicopterMode>& modes, const reach::TubeOptions& tube = {});

/// Where the checked-in library file lives in the source tree.
std::filesystem::path default_library_path();

/// Builds the modes with the default design and writes the library file (graph::save_library:
/// temporary file + rename). Returns the modes it built.
std::vector<HelicopterMode> write_helicopter_library(const std::filesystem::path& path);

}  // namespace switchyard::helicopter
