#pragma once
// The exact byte encodings of the result store (docs/graph.md, "The incremental store"):
// the canonical bytes of a mode and of the analysis settings (the keys), and the encodings of
// a pair analysis and of a tube (the values). Doubles are written as their 64 IEEE bits, so a
// decoded value is the encoded one bit for bit; every decoder checks lengths, tags and ranges
// and throws StoreFormatError on bytes it did not write, never returns a guess.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <switchyard/graph/build.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::graph {

/// Bytes that no encoder of this version wrote (truncated, a wrong tag, a checksum mismatch).
class StoreFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Version of the value encodings below; part of the settings key, so that results written
/// in another encoding are never read (bump it whenever an encoding changes).
inline constexpr std::uint32_t kResultFormatVersion = 2;  // 2: pair analyses carry their explanation

/// 64-bit hash of bytes (MurmurHash64A). For the store's hash index and row checksums; a
/// lookup always confirms a hit by comparing the full bytes.
std::uint64_t store_hash(std::string_view bytes, std::uint64_t seed = 0);

/// Every field of the mode that affects its tube or a pair analysis, in a fixed order, names
/// excluded: the mode's name and its state names (only whether each state name is empty,
/// which changes the wording of reasons). Two modes with equal canonical bytes have the same
/// analyses up to the names in their texts (docs/graph.md).
std::string mode_canonical_bytes(const reach::SetpointMode& mode);

/// Every option that affects a tube or a pair analysis (tube and pair options; not the graph
/// options, which only consistent_graph reads), kResultFormatVersion, and `code_version`
/// (a fingerprint of the analysis code: results of another build of reach are not reused).
std::string settings_canonical_bytes(const BuildOptions& options, std::string_view code_version);

/// Maps each text of a result as it is encoded or decoded (the store replaces mode names by
/// placeholders on the way in and back on the way out).
using TextMap = std::function<std::string(std::string_view)>;

/// The one encoder and decoder of a PairAnalysis: every field (verdict, shape, from_refs,
/// to_refs, largest_product, entry bounds, inside_at_t_star, reason, witness), doubles exact,
/// each string through `text`. A new field of PairAnalysis is added here, in both, and
/// kResultFormatVersion bumped.
std::string encode_pair_analysis(const reach::PairAnalysis& pair, const TextMap& text);
reach::PairAnalysis decode_pair_analysis(std::string_view bytes, const TextMap& text);

/// The tube without its cache and its mode name: decode gives it `mode_name` and a fresh
/// cache; every other member is restored bit for bit.
std::string encode_mode_tube(const reach::ModeTube& tube);
reach::ModeTube decode_mode_tube(std::string_view bytes, const std::string& mode_name);

}  // namespace switchyard::graph
