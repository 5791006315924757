#pragma once
// Files that a command writes, all-or-nothing: each is written to a temporary file in the
// target's folder and renamed over the target only when the command commits. A temporary
// file never survives the process: the destructor removes it, and so do the handlers that
// remove_pending_outputs_on_signals() installs (SIGINT, SIGTERM, SIGHUP, SIGPIPE).

#include <filesystem>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace switchyard::graph {

/// Why an output could not be written. `refused`: the path was rejected before any work (an
/// input of the command, not a regular file, no such folder, the same output twice); the
/// command line exits 2 for these. Otherwise an I/O error, with the operating system's reason.
class OutputError : public std::runtime_error {
 public:
  OutputError(bool refused, const std::string& message) : std::runtime_error(message), refused_(refused) {}
  bool refused() const { return refused_; }

 private:
  bool refused_;
};

/// One output. "-" is standard output (written directly, nothing to rename). A path that
/// names a symbolic link writes the link's target (the link stays). The replaced file keeps
/// its permission bits (and owner, where the process may set it); a new file gets
/// 0666 & ~umask, as an ordinary open() would.
class OutputFile {
 public:
  /// Checks the path (see check_output_path) and creates the temporary file.
  /// Throws OutputError.
  explicit OutputFile(const std::filesystem::path& path, std::span<const std::filesystem::path> inputs = {});
  OutputFile(OutputFile&&) noexcept;
  OutputFile& operator=(OutputFile&&) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Removes the temporary file unless committed.
  ~OutputFile();

  /// The stream to write to. A failed write sets its badbit; finish() then reports the reason.
  std::ostream& stream();
  /// Flushes and syncs the temporary file to disk. Throws OutputError with the OS reason
  /// (e.g. "No space left on device") of the first failed write, flush or sync.
  void finish();
  /// finish() if not done, then renames the temporary file over the target. Throws OutputError.
  void commit();

  bool is_stdout() const;
  /// The path as the user gave it (for messages).
  const std::filesystem::path& path() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Refuses an output path up front (throws OutputError with refused() true): equal to one of
/// `inputs` (the same file, also through a link), an existing path that is not a regular file
/// (directory, device, FIFO, socket) or a dangling link, or a folder that does not exist or is
/// not writable. "-" is accepted.
void check_output_path(const std::filesystem::path& path, std::span<const std::filesystem::path> inputs = {});

/// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGPIPE that remove every pending
/// temporary file, then re-raise the signal with its default action (so the exit status
/// still says which signal ended the process). Also ignores SIGXFSZ, so that a file-size
/// limit is reported as a write error (EFBIG) instead of killing the process. Idempotent.
void remove_pending_outputs_on_signals();

}  // namespace switchyard::graph
