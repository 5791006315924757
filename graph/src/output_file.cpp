// All-or-nothing output files (output_file.hpp).

#include <switchyard/graph/output_file.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <mutex>
#include <vector>

#include <fmt/format.h>

namespace switchyard::graph {

namespace fs = std::filesystem;

namespace {

// --- the registry of pending temporary files, readable from a signal handler ------------------
// A slot's path buffer is the mkstemp template itself, so the handler can unlink it at any
// moment; `used` is set before the file exists and cleared after it is renamed or removed.
constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathMax = 4096;

struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax] = {};
};

std::array<Slot, kSlots>& slots() {
  static std::array<Slot, kSlots> s;
  return s;
}

std::mutex& slots_mutex() {
  static std::mutex m;
  return m;
}

constexpr std::array<int, 4> kCleanupSignals{SIGINT, SIGTERM, SIGHUP, SIGPIPE};

extern "C" void remove_pending_and_reraise(int sig) {
  for (Slot& s : slots()) {
    if (s.used.load(std::memory_order_acquire)) ::unlink(s.path);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

Slot* acquire_slot(const std::string& tmpl) {
  if (tmpl.size() + 1 > kPathMax) throw OutputError(true, fmt::format("the output path {} is too long", tmpl));
  std::lock_guard lock(slots_mutex());
  for (Slot& s : slots()) {
    if (!s.used.load(std::memory_order_relaxed)) {
      std::memcpy(s.path, tmpl.c_str(), tmpl.size() + 1);
      s.used.store(true, std::memory_order_release);
      return &s;
    }
  }
  throw OutputError(false, fmt::format("more than {} output files open at once", kSlots));
}

void release_slot(Slot* s) {
  if (s != nullptr) s->used.store(false, std::memory_order_release);
}

std::string os_reason(int err) { return std::strerror(err); }

// --- a stream buffer over a file descriptor that keeps the first error's errno ----------------
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buffer_(1 << 20) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  int error() const { return error_; }
  int fd() const { return fd_; }
  bool drain() { return flush_buffer(); }

 protected:
  int_type overflow(int_type ch) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  bool flush_buffer() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t w = ::write(fd_, p, left);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        break;
      }
      p += w;
      left -= static_cast<std::size_t>(w);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

/// The file the output replaces: the target of a link, or the path itself.
fs::path resolve_target(const fs::path& path) {
  std::error_code ec;
  const fs::file_status ls = fs::symlink_status(path, ec);
  if (!ec && fs::is_symlink(ls)) {
    const fs::path target = fs::canonical(path, ec);
    if (ec) throw OutputError(true, fmt::format("output {}: a symbolic link whose target cannot be resolved ({})", path.string(), ec.message()));
    return target;
  }
  return path;
}

}  // namespace

void check_output_path(const fs::path& path, std::span<const fs::path> inputs) {
  if (path == "-") return;
  if (path.empty()) throw OutputError(true, "an output path is empty");
  const fs::path target = resolve_target(path);
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  const bool exists = !ec && fs::exists(st);
  if (exists && !fs::is_regular_file(st)) {
    const char* what = fs::is_directory(st)       ? "a directory"
                       : fs::is_fifo(st)          ? "a FIFO"
                       : fs::is_character_file(st) ? "a character device"
                       : fs::is_block_file(st)     ? "a block device"
                       : fs::is_socket(st)         ? "a socket"
                                                   : "not a regular file";
    throw OutputError(true, fmt::format("output {} is {}: refusing to replace it (write to a regular file, or '-' for standard output)",
                                        path.string(), what));
  }
  for (const fs::path& in : inputs) {
    std::error_code e2;
    const bool same = exists ? fs::equivalent(target, in, e2) : false;
    if (same || (!exists && fs::weakly_canonical(target, e2) == fs::weakly_canonical(in, e2))) {
      throw OutputError(true, fmt::format("output {} is the input {}: refusing to overwrite an input", path.string(), in.string()));
    }
  }
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  const fs::file_status ds = fs::status(dir, ec);
  if (ec || !fs::is_directory(ds)) {
    throw OutputError(true, fmt::format("output {}: the folder {} does not exist", path.string(), dir.string()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(true, fmt::format("output {}: cannot write in the folder {}: {}", path.string(), dir.string(), os_reason(errno)));
  }
}

struct OutputFile::State {
  fs::path path;    // as given
  fs::path target;  // what is replaced
  Slot* slot = nullptr;
  int fd = -1;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> os;
  bool finished = false, committed = false;

  std::string tmp() const { return slot != nullptr ? std::string(slot->path) : std::string(); }

  void discard() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (slot != nullptr && !committed) ::unlink(slot->path);
    release_slot(slot);
    slot = nullptr;
  }
};

OutputFile::OutputFile(const fs::path& path, std::span<const fs::path> inputs) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  if (path == "-") {
    s.os = std::make_unique<std::ostream>(std::cout.rdbuf());
    return;
  }
  check_output_path(path, inputs);
  s.target = resolve_target(path);
  fs::path dir = s.target.parent_path();
  const std::string tmpl = (dir.empty() ? fs::path(".") : dir).string() + "/." + s.target.filename().string() + ".tmpXXXXXX";
  s.slot = acquire_slot(tmpl);
  s.fd = ::mkstemp(s.slot->path);
  if (s.fd < 0) {
    const int err = errno;
    release_slot(s.slot);
    s.slot = nullptr;
    throw OutputError(false, fmt::format("cannot create a temporary file for {} in {}: {}", path.string(), dir.string(), os_reason(err)));
  }
  // Permissions: those of the file replaced, or what open(0666) would give under the umask.
  struct stat old {};
  mode_t mode = 0;
  if (::stat(s.target.c_str(), &old) == 0) {
    mode = old.st_mode & 07777;
    if (::fchown(s.fd, old.st_uid, old.st_gid) != 0) { /* not permitted: keep ours */ }
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(s.fd, mode) != 0) {
    const int err = errno;
    s.discard();
    throw OutputError(false, fmt::format("cannot set the permissions of the temporary file for {}: {}", path.string(), os_reason(err)));
  }
  s.buf = std::make_unique<FdBuf>(s.fd);
  s.os = std::make_unique<std::ostream>(s.buf.get());
}

OutputFile::OutputFile(OutputFile&&) noexcept = default;
OutputFile& OutputFile::operator=(OutputFile&&) noexcept = default;

OutputFile::~OutputFile() {
  if (state_) state_->discard();
}

std::ostream& OutputFile::stream() { return *state_->os; }
bool OutputFile::is_stdout() const { return state_->slot == nullptr && state_->fd < 0 && state_->path == "-"; }
const fs::path& OutputFile::path() const { return state_->path; }

void OutputFile::finish() {
  State& s = *state_;
  if (s.finished) return;
  if (is_stdout()) {
    s.os->flush();
    std::cout.flush();
    if (!*s.os || !std::cout) throw OutputError(false, fmt::format("cannot write to standard output: {}", os_reason(errno)));
    s.finished = true;
    return;
  }
  auto fail = [&](const char* what, int err) {
    const std::string tmp = s.tmp();
    s.discard();
    throw OutputError(false, fmt::format("cannot write {} ({} {}): {}", s.path.string(), what, tmp, os_reason(err)));
  };
  s.os->flush();
  if (!s.buf->drain() || s.buf->error() != 0) fail("writing", s.buf->error() != 0 ? s.buf->error() : EIO);
  if (!*s.os) fail("writing", EIO);
  if (::fsync(s.fd) != 0) fail("syncing", errno);
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) fail("closing", errno);
  s.finished = true;
}

void OutputFile::commit() {
  State& s = *state_;
  if (s.committed) return;
  finish();
  if (is_stdout()) {
    s.committed = true;
    return;
  }
  if (::rename(s.slot->path, s.target.c_str()) != 0) {
    const int err = errno;
    const std::string tmp = s.tmp();
    s.discard();
    throw OutputError(false, fmt::format("cannot rename {} to {}: {}", tmp, s.target.string(), os_reason(err)));
  }
  s.committed = true;
  release_slot(s.slot);
  s.slot = nullptr;
}

void remove_pending_outputs_on_signals() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction sa {};
      sa.sa_handler = remove_pending_and_reraise;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;
      ::sigaction(sig, &sa, nullptr);
    }
    std::signal(SIGXFSZ, SIG_IGN);
  });
}

}  // namespace switchyard::graph
