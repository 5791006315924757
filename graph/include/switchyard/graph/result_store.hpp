#pragma once
// The result store: a SQLite file of tubes and pair analyses keyed by the content of the modes
// they depend on and by the analysis settings (docs/graph.md, "The incremental store").
//
// Tables: modes (content-addressed by mode_canonical_bytes, found through a 64-bit hash index
// and always confirmed by comparing the bytes), settings (settings_canonical_bytes), tubes
// (mode, settings), pairs (settings, from mode, to mode), and roots (per library file, the
// modes and settings its last build used; gc keeps what the roots reach). Every stored value
// carries a checksum over its key and its bytes. WAL journal, every write in a transaction:
// a process killed at any moment leaves the store as of its last commit.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace switchyard::graph {

/// The store cannot be used: not a SQLite file, another application's database, another
/// store format version, or corrupt (SQLite's check or a row checksum failed). what() names
/// the file and the reason.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Version of the schema; a store of another version is refused (StoreError).
inline constexpr int kStoreSchemaVersion = 1;

using StoreId = std::int64_t;

/// One pair result as kept by the store.
struct StoredPair {
  StoreId from = 0, to = 0;
  std::string bytes;  ///< encode_pair_analysis
};

/// What `switchyard store info` reports.
struct StoreInfo {
  std::uint64_t file_bytes = 0;  ///< the database file and its WAL
  std::size_t modes = 0, settings = 0, tubes = 0, pairs = 0;
  std::uint64_t tube_bytes = 0, pair_bytes = 0;  ///< payload sizes
  struct Root {
    std::string label;  ///< the library file
    StoreId settings = 0;
    std::size_t modes = 0;
    std::string written;  ///< UTC time of the build that wrote it
  };
  std::vector<Root> roots;
  std::size_t unreachable_tubes = 0, unreachable_pairs = 0, unreachable_modes = 0, unreachable_settings = 0;
};

struct GcResult {
  std::size_t tubes = 0, pairs = 0, modes = 0, settings = 0;  ///< rows deleted
  std::uint64_t bytes_before = 0, bytes_after = 0;
};

class ResultStore {
 public:
  enum class Mode { ReadWrite, ReadOnly };
  struct Options {
    Mode mode = Mode::ReadWrite;
    /// Start from an empty store: an existing FILE (and its -wal, -shm) is deleted first,
    /// whatever it holds.
    bool rebuild = false;
    /// Tests only: bits of the hash the modes index keeps (64: all). Fewer bits make hash
    /// collisions common; results must not change.
    int hash_bits = 64;
  };

  /// Opens or creates the store. Throws StoreError (unusable file) or std::runtime_error (I/O).
  ResultStore(const std::filesystem::path& path, const Options& options);
  ~ResultStore();
  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;

  const std::filesystem::path& path() const;

  /// The ids of these canonical mode byte strings, inserting the new ones (one transaction).
  std::vector<StoreId> mode_ids(const std::vector<std::string>& canonical_bytes);
  /// The id of these canonical settings bytes, inserting them when new.
  StoreId settings_id(const std::string& canonical_bytes);

  /// Every pair stored under `settings` whose two modes are both in `modes`; checksums verified.
  std::vector<StoredPair> pairs(StoreId settings, const std::vector<StoreId>& modes);
  /// The tube of `mode` under `settings`, or an empty string.
  std::string tube(StoreId settings, StoreId mode);

  /// Writes in one transaction (rows already present are kept: same key, same content).
  void put_pairs(StoreId settings, const std::vector<StoredPair>& pairs);
  void put_tube(StoreId settings, StoreId mode, std::string_view bytes);
  /// Records that the library `label` was last built with these modes and settings.
  void put_root(const std::string& label, StoreId settings, const std::vector<StoreId>& modes);

  /// Counts and sizes; with `verify`, also SQLite's integrity check and every row checksum
  /// (StoreError on the first failure).
  StoreInfo info(bool verify);
  /// Deletes every row that no root reaches: a tube (m, s) is kept when some root has settings
  /// s and mode m, a pair (a, b, s) when one root has settings s and both modes a and b, a
  /// mode or settings row when some root names it. Then compacts the file (VACUUM).
  GcResult gc();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace switchyard::graph
