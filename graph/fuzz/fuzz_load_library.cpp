// libFuzzer target for the mode library loader: any input must either load or throw
// switchyard::graph::LoadError; anything else (another exception, a crash, a sanitizer
// report) is a bug. Build and run: docs/graph.md, section "Fuzzing the loader".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <switchyard/graph/library.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const switchyard::graph::ModeLibrary lib = switchyard::graph::load_library_from_string(text, "fuzz.toml");
    // A library that loads must also save and load back.
    (void)switchyard::graph::load_library_from_string(switchyard::graph::library_to_toml(lib), "fuzz-roundtrip.toml");
  } catch (const switchyard::graph::LoadError&) {
  }
  return 0;
}
