// build_graph through a result store (stored_build.hpp).
//
// Names: a pair's texts name its two modes and the state coordinates. The store keys results
// by content only, so the analysis runs on copies of the modes whose names are placeholders
// that no library name can contain: source mode i is "\x1e<i>\x1f", target mode j (a second
// copy, so that a pair (i, i) also names two modes) "\x1eT<j>\x1f", state c "\x1eX<c>\x1f".
// Before a result is stored, its two modes' placeholders become "\x1eF\x1f" (from) and
// "\x1eT\x1f" (to); on the way out they become the library's names. The names enter the
// analysis only as text (plain "{}" substitution), so the texts come out as a build with the
// real names writes them; the tests compare the JSON byte for byte, also for two modes of
// equal content (which share their rows: the pair (a, b) reads the row of (a, a)).

#include <switchyard/graph/stored_build.hpp>

#include <switchyard/graph/assumption1.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph/store_codec.hpp>

#ifndef SWITCHYARD_ANALYSIS_CODE
#error "SWITCHYARD_ANALYSIS_CODE (the fingerprint of the analysis sources) is set by graph/CMakeLists.txt"
#endif

namespace switchyard::graph {

namespace {

constexpr char kOpen = '\x1e', kClose = '\x1f';

std::string mode_placeholder(std::size_t i) { return fmt::format("{}{}{}", kOpen, i, kClose); }
std::string target_placeholder(std::size_t j) { return fmt::format("{}T{}{}", kOpen, j, kClose); }
std::string state_placeholder(std::size_t c) { return fmt::format("{}X{}{}", kOpen, c, kClose); }
const std::string kFromText = std::string{kOpen} + "F" + kClose;
const std::string kToText = std::string{kOpen} + "T" + kClose;

// The library's modes under placeholder names: mode_placeholder(i), or target_placeholder(i)
// for the copies that are the targets of pairs.
std::vector<reach::SetpointMode> placeholder_modes(const ModeLibrary& lib, bool targets) {
  std::vector<reach::SetpointMode> out = lib.modes;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (lib.modes[i].name.find(kOpen) != std::string::npos)
      throw std::invalid_argument(fmt::format("build_graph_with_store: mode {} has a name with the byte 0x1e", i));
    if (lib.modes[i].state_names != lib.modes[0].state_names)
      throw std::invalid_argument(fmt::format("build_graph_with_store: modes '{}' and '{}' name the states differently",
                                              lib.modes[0].name, lib.modes[i].name));
    out[i].name = targets ? target_placeholder(i) : mode_placeholder(i);
    for (std::size_t c = 0; c < out[i].state_names.size(); ++c)
      if (!out[i].state_names[c].empty()) out[i].state_names[c] = state_placeholder(c);
  }
  return out;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

// A text of pair (i, j) as the store keeps it.
std::string store_text(std::string_view text, std::size_t i, std::size_t j) {
  std::string s(text);
  if (s.find(kOpen) == std::string::npos) return s;
  replace_all(s, mode_placeholder(i), kFromText);
  replace_all(s, target_placeholder(j), kToText);
  for (std::size_t at = s.find(kOpen); at != std::string::npos; at = s.find(kOpen, at + 1)) {
    const char c = at + 1 < s.size() ? s[at + 1] : '\0';
    const bool known = s.compare(at, kFromText.size(), kFromText) == 0 || s.compare(at, kToText.size(), kToText) == 0 ||
                       (c == 'X' && at + 2 < s.size() && s[at + 2] >= '0' && s[at + 2] <= '9');
    if (!known) throw std::logic_error("build_graph_with_store: a pair's text names a third mode");
  }
  return s;
}

// A stored text with the library's names (anything but the three placeholders: bytes that no
// store_text wrote).
std::string output_text(std::string_view text, const reach::SetpointMode& from, const reach::SetpointMode& to) {
  std::string out;
  out.reserve(text.size() + 32);
  std::size_t pos = 0;
  for (std::size_t at = text.find(kOpen); at != std::string_view::npos; at = text.find(kOpen, pos)) {
    out.append(text.substr(pos, at - pos));
    const std::size_t close = text.find(kClose, at + 1);
    if (close == std::string_view::npos) throw StoreFormatError("a stored text with an unterminated placeholder");
    const std::string_view key = text.substr(at + 1, close - at - 1);
    if (key == "F") {
      out += from.name;
    } else if (key == "T") {
      out += to.name;
    } else if (key.size() >= 2 && key[0] == 'X' && key.size() <= 8 && key.find_first_not_of("0123456789", 1) == std::string_view::npos) {
      const std::size_t c = std::stoul(std::string(key.substr(1)));
      if (c >= from.state_names.size()) throw StoreFormatError("a stored text names a state coordinate the mode lacks");
      out += from.state_names[c];
    } else {
      throw StoreFormatError("a stored text with an unknown placeholder");
    }
    pos = close + 1;
  }
  out.append(text.substr(pos));
  return out;
}

// Writes pair results from the workers in transactions of a few thousand rows, from its own
// thread (the store's connection is used by this thread alone while the pairs run).
class PairWriter {
 public:
  PairWriter(ResultStore& store, StoreId settings) : store_(store), settings_(settings), thread_([this] { loop(); }) {}
  ~PairWriter() { stop(); }
  PairWriter(const PairWriter&) = delete;
  PairWriter& operator=(const PairWriter&) = delete;

  void add(StoredPair p) {
    std::lock_guard lock(mutex_);
    pending_.push_back(std::move(p));
    if (pending_.size() >= kBatch) wake_.notify_one();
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
      bool last = false;
      {
        std::unique_lock lock(mutex_);
        wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return done_ || pending_.size() >= kBatch; });
        batch.swap(pending_);
        last = done_;
      }
      if (!batch.empty() && !error_) {
        try {
          store_.put_pairs(settings_, batch);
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
  bool done_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace

std::string_view analysis_code_version() { return SWITCHYARD_ANALYSIS_CODE; }

StoredBuild build_graph_with_store(const ModeLibrary& library, const BuildOptions& options, ResultStore& store,
                                   const std::string& root_label) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = library.modes.size();
  StoredBuild out;
  const auto t0 = clock::now();
  const std::vector<reach::SetpointMode> modes = placeholder_modes(library, false);
  const std::vector<reach::SetpointMode> targets = placeholder_modes(library, true);
  std::vector<std::string> canonical(n);
  for (std::size_t i = 0; i < n; ++i) canonical[i] = mode_canonical_bytes(library.modes[i]);
  const std::vector<StoreId> ids = store.mode_ids(canonical);
  const StoreId settings = store.settings_id(settings_canonical_bytes(options, analysis_code_version()));

  // The first library index of each distinct mode: equal modes share their rows.
  std::unordered_map<StoreId, std::size_t> first;
  std::vector<std::size_t> rep(n);
  for (std::size_t i = 0; i < n; ++i) rep[i] = first.emplace(ids[i], i).first->second;

  std::vector<std::string> enc(n * n);
  std::vector<char> have(n * n, 0);
  for (StoredPair& p : store.pairs(settings, ids)) {
    const std::size_t k = first.at(p.from) * n + first.at(p.to);
    enc[k] = std::move(p.bytes);
    have[k] = 1;
  }
  std::vector<std::size_t> missing;
  std::vector<std::size_t> left(n, 0);  // missing pairs per source mode
  for (std::size_t i = 0; i < n; ++i) {
    if (rep[i] != i) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (rep[j] == j && !have[i * n + j]) {
        missing.push_back(i * n + j);
        ++left[i];
      }
    }
  }

  // --- the tubes of the modes with missing pairs: read, or computed and written ------------
  std::vector<reach::ModeTube> tubes(n);
  std::vector<std::string> tube_bytes(n);
  std::vector<std::size_t> need;
  for (std::size_t i = 0; i < n; ++i) {
    if (left[i] == 0) continue;
    need.push_back(i);
    tube_bytes[i] = store.tube(settings, ids[i]);
  }
  std::vector<char> computed(n, 0);
  tbb::parallel_for(std::size_t{0}, need.size(), [&](std::size_t q) {
    const std::size_t i = need[q];
    if (tube_bytes[i].empty()) {
      tubes[i] = reach::mode_tube(modes[i], options.tube);
      computed[i] = 1;
    } else {
      tubes[i] = decode_mode_tube(tube_bytes[i], modes[i].name);
      tube_bytes[i] = std::string();
    }
  });
  for (std::size_t i : need) {
    if (computed[i]) {
      store.put_tube(settings, ids[i], encode_mode_tube(tubes[i]));  // one at a time: a tube is ~0.2 MB
      ++out.stats.tubes_computed;
    } else {
      ++out.stats.tubes_read;
    }
  }
  // Assumption 1 of every mode (graph/assumption1.hpp): on its tube when it was needed above,
  // else on a fresh one (not stored: a proof costs about one tube).
  std::vector<reach::InvarianceResult> assumption1(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (rep[i] == i) assumption1[i] = mode_assumption1(library.modes[i], options.tube, left[i] > 0 ? &tubes[i] : nullptr);
  });
  for (std::size_t i = 0; i < n; ++i) assumption1[i] = assumption1[rep[i]];
  const auto t1 = clock::now();

  // --- the missing pairs, written as they complete ---------------------------------------
  reach::PairOptions pair_options = options.pair;
  pair_options.keep_table = false;
  std::vector<std::atomic<std::size_t>> remaining(n);
  for (std::size_t i = 0; i < n; ++i) remaining[i].store(left[i]);
  std::atomic<std::size_t> done{0};
  {
    PairWriter writer(store, settings);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, missing.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t q = r.begin(); q != r.end(); ++q) {
        const std::size_t k = missing[q], i = k / n, j = k % n;
        const reach::PairAnalysis pa = reach::analyse_pair(modes[i], targets[j], tubes[i], pair_options);
        enc[k] = encode_pair_analysis(pa, [&](std::string_view s) { return store_text(s, i, j); });
        writer.add({ids[i], ids[j], enc[k]});
        if (remaining[i].fetch_sub(1) == 1) tubes[i] = reach::ModeTube{};
      }
      const std::size_t now = done.fetch_add(r.size()) + r.size();
      if (options.progress) options.progress(now, missing.size());
    });
    writer.finish();
  }
  out.stats.pairs_computed = missing.size();
  out.stats.pairs_read = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) out.stats.pairs_read += rep[i] == i && rep[j] == j && have[i * n + j];

  // --- every pair from its stored form, with the library's names --------------------------
  out.built.pairs.resize(n * n);
  tbb::parallel_for(std::size_t{0}, n * n, [&](std::size_t k) {
    const std::size_t i = k / n, j = k % n;
    out.built.pairs[k] = decode_pair_analysis(enc[rep[i] * n + rep[j]], [&](std::string_view s) {
      return output_text(s, library.modes[i], library.modes[j]);
    });
  });
  store.put_root(root_label, settings, ids);
  // The encoded rows (about 70 MB at N = 500) are no longer needed: freed before Algorithm 1
  // allocates the graph, which then reuses their memory instead of faulting in fresh pages.
  std::vector<std::string>().swap(enc);
  std::vector<reach::ModeTube>().swap(tubes);
  const auto t2 = clock::now();

  restrict_to_assumption1(out.built.pairs, assumption1, library.mode_names());
  out.built.graph = options.keep_pairs ? consistent_graph(library.mode_names(), out.built.pairs, options.graph)
                                       : consistent_graph(library.mode_names(), std::move(out.built.pairs), options.graph);
  out.built.graph.assumption1 = std::move(assumption1);
  const auto t3 = clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  out.built.timings = {secs(t0, t1), secs(t1, t2), secs(t2, t3)};
  return out;
}

}  // namespace switchyard::graph
