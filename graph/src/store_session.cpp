// A build through the result store in steps (store_session.hpp).

#include <switchyard/graph/store_session.hpp>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <utility>

#include <tbb/parallel_for.h>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/store_codec.hpp>
#include <switchyard/graph/stored_build.hpp>

namespace switchyard::graph {

// Writes tubes and pair results in transactions (a tube alone, pairs a few thousand at a time)
// from its own thread: the store's connection is used by this thread alone while pairs are
// computed.
class StoreSession::Writer {
 public:
  Writer(ResultStore& store, StoreId settings) : store_(store), settings_(settings), thread_([this] { loop(); }) {}
  ~Writer() { stop(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void add(StoredPair p) {
    std::lock_guard lock(mutex_);
    pending_.push_back(std::move(p));
    if (pending_.size() >= kBatch) wake_.notify_one();
  }
  void add_tube(StoreId mode, std::string bytes) {
    std::lock_guard lock(mutex_);
    tubes_.emplace_back(mode, std::move(bytes));
    wake_.notify_one();
  }
  /// Writes what is pending and ends the thread; rethrows the writer's error.
  void finish() {
    stop();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t kBatch = 4096;
  void stop() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  void loop() {
    for (;;) {
      std::vector<StoredPair> batch;
      std::vector<std::pair<StoreId, std::string>> tubes;
      bool last = false;
      {
        std::unique_lock lock(mutex_);
        wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return done_ || pending_.size() >= kBatch || !tubes_.empty(); });
        batch.swap(pending_);
        tubes.swap(tubes_);
        last = done_;
      }
      if (!error_) {
        try {
          for (const auto& [mode, bytes] : tubes) store_.put_tube(settings_, mode, bytes);  // one at a time: a tube is ~0.2 MB
          if (!batch.empty()) store_.put_pairs(settings_, batch);
        } catch (...) {
          error_ = std::current_exception();
        }
      }
      if (last) return;
    }
  }
  ResultStore& store_;
  StoreId settings_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<StoredPair> pending_;
  std::vector<std::pair<StoreId, std::string>> tubes_;
  bool done_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

StoreSession::StoreSession(const ModeLibrary& library, const BuildOptions& options, ResultStore& store)
    : library_(library), options_(options), store_(store), modes_(placeholder_modes(library)) {
  const std::size_t n = library.modes.size();
  std::vector<std::string> canonical(n);
  for (std::size_t i = 0; i < n; ++i) canonical[i] = mode_canonical_bytes(library.modes[i]);
  ids_ = store.mode_ids(canonical);
  settings_ = store.settings_id(settings_canonical_bytes(options, analysis_code_version()));

  // The first library index of each distinct mode: equal modes share their rows.
  std::unordered_map<StoreId, std::size_t> first;
  rep_.resize(n);
  for (std::size_t i = 0; i < n; ++i) rep_[i] = first.emplace(ids_[i], i).first->second;

  enc_.resize(n * n);
  std::vector<char> have(n * n, 0);
  for (StoredPair& p : store.pairs(settings_, ids_)) {
    const std::size_t k = first.at(p.from) * n + first.at(p.to);
    enc_[k] = std::move(p.bytes);
    have[k] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (rep_[i] != i) continue;
    Row row{i, {}};
    for (std::size_t j = 0; j < n; ++j) {
      if (rep_[j] != j) continue;
      if (have[i * n + j]) {
        ++stats_.pairs_read;
      } else {
        row.targets.push_back(j);
      }
    }
    if (!row.targets.empty()) rows_.push_back(std::move(row));
  }
  // The tubes of the rows, read now: the writer thread owns the connection from here on.
  stored_tubes_.resize(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    stored_tubes_[r] = store.tube(settings_, ids_[rows_[r].from]);
    stats_.tubes_read += !stored_tubes_[r].empty();
  }
  writer_ = std::make_unique<Writer>(store, settings_);
}

StoreSession::~StoreSession() = default;

std::string StoreSession::take_stored_tube(std::size_t r) { return std::move(stored_tubes_.at(r)); }

void StoreSession::put_tube(std::size_t i, std::string bytes) {
  ++stats_.tubes_computed;
  writer_->add_tube(ids_[i], std::move(bytes));
}

void StoreSession::put_pair(std::size_t i, std::size_t j, std::string bytes) {
  const std::size_t k = i * library_.modes.size() + j;
  writer_->add({ids_[i], ids_[j], bytes});
  enc_[k] = std::move(bytes);
  pairs_put_.fetch_add(1, std::memory_order_relaxed);
}

StoredBuild StoreSession::finish(const std::string& root_label, std::vector<reach::InvarianceResult> assumption1) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::size_t n = library_.modes.size();
  writer_->finish();
  std::size_t missing = 0;
  for (const Row& row : rows_) missing += row.targets.size();
  if (pairs_put_.load() != missing || assumption1.size() != n)
    throw std::logic_error("StoreSession::finish: a missing pair was not put, or Assumption 1 is not given for every mode");
  StoredBuild out;
  out.stats = stats_;
  out.stats.pairs_computed = pairs_put_.load();

  // --- every pair from its stored form, with the library's names --------------------------
  out.built.pairs.resize(n * n);
  tbb::parallel_for(std::size_t{0}, n * n, [&](std::size_t k) {
    const std::size_t i = k / n, j = k % n;
    out.built.pairs[k] = decode_pair_analysis(enc_[rep_[i] * n + rep_[j]], [&](std::string_view s) {
      return output_text(s, library_.modes[i], library_.modes[j]);
    });
  });
  store_.put_root(root_label, settings_, ids_);
  // The encoded rows (about 70 MB at N = 500) are no longer needed: freed before Algorithm 1
  // allocates the graph, which then reuses their memory instead of faulting in fresh pages.
  std::vector<std::string>().swap(enc_);
  const auto t1 = clock::now();

  for (std::size_t i = 0; i < n; ++i) assumption1[i] = assumption1[rep_[i]];
  restrict_to_assumption1(out.built.pairs, assumption1, library_.mode_names());
  out.built.graph = options_.keep_pairs ? consistent_graph(library_.mode_names(), out.built.pairs, options_.graph)
                                        : consistent_graph(library_.mode_names(), std::move(out.built.pairs), options_.graph);
  out.built.graph.assumption1 = std::move(assumption1);
  const auto t2 = clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  out.built.timings = {0.0, secs(t0, t1), secs(t1, t2)};
  return out;
}

}  // namespace switchyard::graph
