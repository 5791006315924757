// The result store over SQLite (result_store.hpp).

#include <switchyard/graph/result_store.hpp>

#include <chrono>
#include <cstring>
#include <ctime>
#include <thread>
#include <unordered_set>

#include <fmt/format.h>
#include <sqlite3.h>

#include <switchyard/graph/store_codec.hpp>

namespace switchyard::graph {

namespace {

constexpr std::int32_t kApplicationId = 0x53575944;  // "SWYD"

const char* const kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE modes(id INTEGER PRIMARY KEY, hash INTEGER NOT NULL, bytes BLOB NOT NULL, checksum INTEGER NOT NULL);
CREATE INDEX modes_hash ON modes(hash);
CREATE TABLE settings(id INTEGER PRIMARY KEY, hash INTEGER NOT NULL, bytes BLOB NOT NULL, checksum INTEGER NOT NULL);
CREATE INDEX settings_hash ON settings(hash);
CREATE TABLE tubes(settings INTEGER NOT NULL, mode INTEGER NOT NULL, data BLOB NOT NULL, PRIMARY KEY(settings, mode));
CREATE TABLE pairs(settings INTEGER NOT NULL, from_mode INTEGER NOT NULL, to_mode INTEGER NOT NULL, data BLOB NOT NULL,
                   PRIMARY KEY(settings, from_mode, to_mode)) WITHOUT ROWID;
CREATE TABLE roots(label TEXT PRIMARY KEY, settings INTEGER NOT NULL, modes BLOB NOT NULL, written TEXT NOT NULL,
                   checksum INTEGER NOT NULL);
)sql";

std::int64_t as_sql(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// The checksum of a value bound to its key: a row whose key or bytes changed fails it.
std::uint64_t keyed_checksum(std::string_view bytes, std::initializer_list<std::int64_t> key) {
  std::uint64_t seed = 0x9E3779B97F4A7C15ULL;
  for (std::int64_t k : key) seed = store_hash(std::string_view(reinterpret_cast<const char*>(&k), sizeof k), seed);  // NOLINT
  return store_hash(bytes, seed);
}

std::string sealed(std::string_view payload, std::initializer_list<std::int64_t> key) {
  std::string out(payload);
  const std::uint64_t c = keyed_checksum(payload, key);
  out.append(reinterpret_cast<const char*>(&c), sizeof c);  // NOLINT: little-endian bytes
  return out;
}

}  // namespace

struct ResultStore::Impl {
  std::filesystem::path path;
  sqlite3* db = nullptr;
  int hash_bits = 64;

  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  [[noreturn]] void fail(int rc, std::string_view doing) const {
    const char* msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    const int primary = rc & 0xff;
    if (primary == SQLITE_NOTADB)
      throw StoreError(fmt::format("store {}: not a SQLite database (a foreign or corrupt file; --rebuild-store replaces it)", path.string()));
    if (primary == SQLITE_CORRUPT)
      throw StoreError(fmt::format("store {}: the database is corrupt ({}, while {}; --rebuild-store replaces it)", path.string(), msg, doing));
    throw StoreError(fmt::format("store {}: {} while {}", path.string(), msg, doing));
  }
  [[noreturn]] void corrupt(std::string_view what) const {
    throw StoreError(fmt::format("store {}: the database is corrupt ({}; --rebuild-store replaces it)", path.string(), what));
  }
  void check(int rc, std::string_view doing) const {
    if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) fail(rc, doing);
  }
  void exec(const char* sql) { check(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), sql); }

  // Switches to WAL. Changing the journal mode takes an exclusive lock and, unlike other
  // statements, may fail with SQLITE_BUSY without waiting in the busy handler (two processes
  // opening a new store at once): retried for as long as busy_timeout would wait.
  void use_wal() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (;;) {
      const int rc = sqlite3_exec(db, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
      const int primary = rc & 0xff;
      if ((primary != SQLITE_BUSY && primary != SQLITE_LOCKED) || std::chrono::steady_clock::now() >= until) {
        check(rc, "PRAGMA journal_mode = WAL");
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  std::uint64_t index_hash(std::string_view bytes) const {
    const std::uint64_t h = store_hash(bytes);
    return hash_bits >= 64 ? h : h & ((std::uint64_t{1} << hash_bits) - 1);
  }

  class Stmt {
   public:
    Stmt(Impl& s, const char* sql) : s_(s), sql_(sql) { s.check(sqlite3_prepare_v2(s.db, sql, -1, &st_, nullptr), sql); }
    ~Stmt() { sqlite3_finalize(st_); }
    Stmt(const Stmt&) = delete;
    Stmt& operator=(const Stmt&) = delete;
    Stmt& bind(int i, std::int64_t v) {
      s_.check(sqlite3_bind_int64(st_, i, v), sql_);
      return *this;
    }
    Stmt& bind(int i, std::string_view blob) {
      s_.check(sqlite3_bind_blob64(st_, i, blob.data(), blob.size(), SQLITE_TRANSIENT), sql_);
      return *this;
    }
    Stmt& text(int i, std::string_view t) {
      s_.check(sqlite3_bind_text64(st_, i, t.data(), t.size(), SQLITE_TRANSIENT, SQLITE_UTF8), sql_);
      return *this;
    }
    bool step() {
      const int rc = sqlite3_step(st_);
      if (rc == SQLITE_ROW) return true;
      if (rc == SQLITE_DONE) return false;
      s_.fail(rc, sql_);
    }
    void run() {
      while (step()) {
      }
      reset();
    }
    void reset() {
      sqlite3_reset(st_);
      sqlite3_clear_bindings(st_);
    }
    std::int64_t i64(int c) { return sqlite3_column_int64(st_, c); }
    std::string_view blob(int c) {
      const void* p = sqlite3_column_blob(st_, c);
      const int n = sqlite3_column_bytes(st_, c);
      return p ? std::string_view(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string_view();
    }

   private:
    Impl& s_;
    const char* sql_;
    sqlite3_stmt* st_ = nullptr;
  };

  std::int64_t scalar(const char* sql) {
    Stmt q(*this, sql);
    return q.step() ? q.i64(0) : 0;
  }

  // The payload of a sealed value, after its checksum was verified against the key.
  std::string_view unseal(std::string_view data, std::initializer_list<std::int64_t> key, std::string_view what) const {
    if (data.size() < 8) corrupt(fmt::format("a {} row shorter than its checksum", what));
    const std::string_view payload = data.substr(0, data.size() - 8);
    std::uint64_t c;
    std::memcpy(&c, data.data() + payload.size(), 8);
    if (c != keyed_checksum(payload, key)) corrupt(fmt::format("a {} row fails its checksum", what));
    return payload;
  }

  // Finds or inserts a content-addressed row of `table` (modes or settings).
  StoreId content_id(const char* select, const char* insert, const char* set_checksum, const std::string& bytes) {
    const std::uint64_t h = index_hash(bytes);
    Stmt q(*this, select);
    q.bind(1, as_sql(h));
    while (q.step()) {
      if (q.blob(1) == bytes) {
        const StoreId id = q.i64(0);
        if (static_cast<std::uint64_t>(q.i64(2)) != keyed_checksum(bytes, {id})) corrupt("a content row fails its checksum");
        return id;
      }
    }
    Stmt ins(*this, insert);
    ins.bind(1, as_sql(h)).bind(2, bytes).run();
    const StoreId id = sqlite3_last_insert_rowid(db);
    Stmt up(*this, set_checksum);
    up.bind(1, as_sql(keyed_checksum(bytes, {id}))).bind(2, id).run();
    return id;
  }

  // Runs `f` in a write transaction (BEGIN IMMEDIATE: concurrent writers wait on busy_timeout).
  template <class F>
  auto write(F&& f) {
    exec("BEGIN IMMEDIATE");
    try {
      if constexpr (std::is_void_v<decltype(f())>) {
        f();
        exec("COMMIT");
      } else {
        auto r = f();
        exec("COMMIT");
        return r;
      }
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  // Fills the temporary table root_modes(root, settings, mode) from the roots (checksums verified).
  void fill_root_modes(StoreInfo* info) {
    Impl& s = *this;
    s.exec("CREATE TEMP TABLE IF NOT EXISTS root_modes(root INTEGER NOT NULL, settings INTEGER NOT NULL, mode INTEGER NOT NULL)");
    s.exec("DELETE FROM temp.root_modes");
    s.exec("CREATE INDEX IF NOT EXISTS temp.root_modes_key ON root_modes(settings, mode, root)");
    Stmt q(s, "SELECT rowid, label, settings, modes, written, checksum FROM roots ORDER BY label");
    Stmt ins(s, "INSERT INTO temp.root_modes(root, settings, mode) VALUES (?1, ?2, ?3)");
    while (q.step()) {
      const std::int64_t root = q.i64(0), settings = q.i64(2);
      const std::string label(q.blob(1));
      const std::string_view blob = q.blob(3);
      if (blob.size() % sizeof(StoreId) != 0 || static_cast<std::uint64_t>(q.i64(5)) != keyed_checksum(std::string(blob) + label, {settings}))
        s.corrupt("a root row fails its checksum");
      const std::size_t n = blob.size() / sizeof(StoreId);
      for (std::size_t k = 0; k < n; ++k) {
        StoreId id;
        std::memcpy(&id, blob.data() + k * sizeof(StoreId), sizeof id);
        ins.bind(1, root).bind(2, settings).bind(3, id).run();
      }
      if (info) info->roots.push_back({label, settings, n, std::string(q.blob(4))});
    }
  }

  void open(const Options& o) {
    const bool ro = o.mode == Mode::ReadOnly;
    if (ro && !std::filesystem::exists(path)) throw StoreError(fmt::format("store {}: no such file", path.string()));
    const int flags = ro ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
    if (rc != SQLITE_OK) fail(rc, "opening");
    sqlite3_extended_result_codes(db, 1);
    exec("PRAGMA busy_timeout = 60000");
    const std::int64_t tables = scalar("SELECT count(*) FROM sqlite_master");
    std::int64_t app = scalar("PRAGMA application_id");
    if (tables == 0 && app == 0) {
      if (ro) throw StoreError(fmt::format("store {}: an empty database, not a switchyard store", path.string()));
      // 64 KB pages (set before the first table and before WAL, which fix it): a tube is ~0.2 MB
      // and SQLite reads a blob's overflow pages one by one, so 4 KB pages cost ~50 reads per tube.
      exec("PRAGMA page_size = 65536");
      use_wal();
      write([&] {
        // Another process may have created it since the check above.
        if (scalar("SELECT count(*) FROM sqlite_master") != 0) return;
        exec(kSchema);
        exec(fmt::format("PRAGMA application_id = {}", kApplicationId).c_str());
        exec(fmt::format("PRAGMA user_version = {}", kStoreSchemaVersion).c_str());
        Stmt m(*this, "INSERT INTO meta(key, value) VALUES ('created_by', ?1)");
        m.text(1, fmt::format("switchyard, result format {}", kResultFormatVersion)).run();
      });
      app = scalar("PRAGMA application_id");
    }
    if (app != kApplicationId)
      throw StoreError(fmt::format("store {}: a SQLite database of another application (application_id {:#x}, expected {:#x}); "
                                   "--rebuild-store replaces it",
                                   path.string(), app, kApplicationId));
    const std::int64_t version = scalar("PRAGMA user_version");
    if (version != kStoreSchemaVersion)
      throw StoreError(fmt::format("store {}: schema version {}, this switchyard reads version {} (--rebuild-store replaces it)",
                                   path.string(), version, kStoreSchemaVersion));
    if (!ro) {
      use_wal();
      exec("PRAGMA synchronous = NORMAL");
    }
  }
};

ResultStore::ResultStore(const std::filesystem::path& path, const Options& options) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->hash_bits = std::clamp(options.hash_bits, 0, 64);
  if (options.rebuild && options.mode == Mode::ReadWrite) {
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::error_code ec;
      std::filesystem::remove(path.string() + suffix, ec);
      if (ec) throw StoreError(fmt::format("store {}: cannot remove {}{}: {}", path.string(), path.string(), suffix, ec.message()));
    }
  }
  impl_->open(options);
}

ResultStore::~ResultStore() = default;
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;

const std::filesystem::path& ResultStore::path() const { return impl_->path; }

std::vector<StoreId> ResultStore::mode_ids(const std::vector<std::string>& bytes) {
  return impl_->write([&] {
    std::vector<StoreId> ids;
    ids.reserve(bytes.size());
    for (const std::string& b : bytes) {
      ids.push_back(impl_->content_id("SELECT id, bytes, checksum FROM modes WHERE hash = ?1 ORDER BY id",
                                      "INSERT INTO modes(hash, bytes, checksum) VALUES (?1, ?2, 0)",
                                      "UPDATE modes SET checksum = ?1 WHERE id = ?2", b));
    }
    return ids;
  });
}

StoreId ResultStore::settings_id(const std::string& bytes) {
  return impl_->write([&] {
    return impl_->content_id("SELECT id, bytes, checksum FROM settings WHERE hash = ?1 ORDER BY id",
                             "INSERT INTO settings(hash, bytes, checksum) VALUES (?1, ?2, 0)",
                             "UPDATE settings SET checksum = ?1 WHERE id = ?2", bytes);
  });
}

std::vector<StoredPair> ResultStore::pairs(StoreId settings, const std::vector<StoreId>& modes) {
  const std::unordered_set<StoreId> wanted(modes.begin(), modes.end());
  std::vector<StoredPair> out;
  impl_->exec("BEGIN");  // one snapshot
  try {
    Impl::Stmt q(*impl_, "SELECT from_mode, to_mode, data FROM pairs WHERE settings = ?1");
    q.bind(1, settings);
    while (q.step()) {
      const StoreId a = q.i64(0), b = q.i64(1);
      if (!wanted.count(a) || !wanted.count(b)) continue;
      out.push_back({a, b, std::string(impl_->unseal(q.blob(2), {settings, a, b}, "pair"))});
    }
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl_->exec("COMMIT");
  return out;
}

std::string ResultStore::tube(StoreId settings, StoreId mode) {
  Impl::Stmt q(*impl_, "SELECT data FROM tubes WHERE settings = ?1 AND mode = ?2");
  q.bind(1, settings).bind(2, mode);
  if (!q.step()) return {};
  return std::string(impl_->unseal(q.blob(0), {settings, mode}, "tube"));
}

void ResultStore::put_pairs(StoreId settings, const std::vector<StoredPair>& pairs) {
  impl_->write([&] {
    Impl::Stmt ins(*impl_, "INSERT OR IGNORE INTO pairs(settings, from_mode, to_mode, data) VALUES (?1, ?2, ?3, ?4)");
    for (const StoredPair& p : pairs) {
      ins.bind(1, settings).bind(2, p.from).bind(3, p.to).bind(4, sealed(p.bytes, {settings, p.from, p.to})).run();
    }
  });
}

void ResultStore::put_tube(StoreId settings, StoreId mode, std::string_view bytes) {
  impl_->write([&] {
    Impl::Stmt ins(*impl_, "INSERT OR IGNORE INTO tubes(settings, mode, data) VALUES (?1, ?2, ?3)");
    ins.bind(1, settings).bind(2, mode).bind(3, sealed(bytes, {settings, mode})).run();
  });
}

void ResultStore::put_root(const std::string& label, StoreId settings, const std::vector<StoreId>& modes) {
  std::string blob(reinterpret_cast<const char*>(modes.data()), modes.size() * sizeof(StoreId));  // NOLINT: little-endian
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  impl_->write([&] {
    Impl::Stmt ins(*impl_, "INSERT OR REPLACE INTO roots(label, settings, modes, written, checksum) VALUES (?1, ?2, ?3, ?4, ?5)");
    ins.text(1, label).bind(2, settings).bind(3, blob).text(4, when);
    ins.bind(5, as_sql(keyed_checksum(blob + label, {settings}))).run();
  });
}

namespace {

const char* const kUnreachableTubes =
    "FROM tubes WHERE NOT EXISTS (SELECT 1 FROM temp.root_modes r WHERE r.settings = tubes.settings AND r.mode = tubes.mode)";
const char* const kUnreachablePairs =
    "FROM pairs WHERE NOT EXISTS (SELECT 1 FROM temp.root_modes a JOIN temp.root_modes b ON b.settings = a.settings AND "
    "b.mode = pairs.to_mode AND b.root = a.root WHERE a.settings = pairs.settings AND a.mode = pairs.from_mode)";
const char* const kUnreachableModes = "FROM modes WHERE id NOT IN (SELECT mode FROM temp.root_modes)";
const char* const kUnreachableSettings = "FROM settings WHERE id NOT IN (SELECT settings FROM temp.root_modes)";

std::uint64_t file_bytes(const std::filesystem::path& p) {
  std::uint64_t total = 0;
  for (const char* suffix : {"", "-wal"}) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(p.string() + suffix, ec);
    if (!ec) total += n;
  }
  return total;
}

}  // namespace

StoreInfo ResultStore::info(bool verify) {
  Impl& s = *impl_;
  StoreInfo out;
  s.exec("BEGIN");
  try {
    if (verify) {
      Impl::Stmt ic(s, "PRAGMA integrity_check");
      while (ic.step()) {
        const std::string_view r = ic.blob(0);
        if (r != "ok") s.corrupt(fmt::format("SQLite's integrity check: {}", r));
      }
    }
    s.fill_root_modes(&out);
    auto count = [&](const char* sql) { return static_cast<std::size_t>(s.scalar(sql)); };
    out.modes = count("SELECT count(*) FROM modes");
    out.settings = count("SELECT count(*) FROM settings");
    out.tubes = count("SELECT count(*) FROM tubes");
    out.pairs = count("SELECT count(*) FROM pairs");
    out.tube_bytes = static_cast<std::uint64_t>(s.scalar("SELECT coalesce(sum(length(data)), 0) FROM tubes"));
    out.pair_bytes = static_cast<std::uint64_t>(s.scalar("SELECT coalesce(sum(length(data)), 0) FROM pairs"));
    out.unreachable_tubes = count(fmt::format("SELECT count(*) {}", kUnreachableTubes).c_str());
    out.unreachable_pairs = count(fmt::format("SELECT count(*) {}", kUnreachablePairs).c_str());
    out.unreachable_modes = count(fmt::format("SELECT count(*) {}", kUnreachableModes).c_str());
    out.unreachable_settings = count(fmt::format("SELECT count(*) {}", kUnreachableSettings).c_str());
    if (verify) {
      for (const char* table : {"modes", "settings"}) {
        Impl::Stmt q(s, table == std::string_view("modes") ? "SELECT id, hash, bytes, checksum FROM modes"
                                                           : "SELECT id, hash, bytes, checksum FROM settings");
        while (q.step()) {
          if (static_cast<std::uint64_t>(q.i64(3)) != keyed_checksum(q.blob(2), {q.i64(0)}))
            s.corrupt(fmt::format("a {} row fails its checksum", table));
        }
      }
      Impl::Stmt t(s, "SELECT settings, mode, data FROM tubes");
      while (t.step()) (void)s.unseal(t.blob(2), {t.i64(0), t.i64(1)}, "tube");
      Impl::Stmt p(s, "SELECT settings, from_mode, to_mode, data FROM pairs");
      while (p.step()) (void)s.unseal(p.blob(3), {p.i64(0), p.i64(1), p.i64(2)}, "pair");
    }
  } catch (...) {
    sqlite3_exec(s.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  s.exec("COMMIT");
  out.file_bytes = file_bytes(s.path);
  return out;
}

GcResult ResultStore::gc() {
  Impl& s = *impl_;
  GcResult out;
  out.bytes_before = file_bytes(s.path);
  s.write([&] {
    s.fill_root_modes(nullptr);
    auto erase = [&](const char* from) {
      s.exec(fmt::format("DELETE {}", from).c_str());
      return static_cast<std::size_t>(sqlite3_changes64(s.db));
    };
    out.tubes = erase(kUnreachableTubes);
    out.pairs = erase(kUnreachablePairs);
    out.modes = erase(kUnreachableModes);
    out.settings = erase(kUnreachableSettings);
  });
  s.exec("VACUUM");
  s.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  out.bytes_after = file_bytes(s.path);
  return out;
}

}  // namespace switchyard::graph
