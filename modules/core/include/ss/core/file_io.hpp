// Whole-file reads with a size limit, and atomic writes (temporary file in the same folder, then
// rename), so that an output is either complete or absent, never half-written.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ss {

inline constexpr std::uint64_t kMaxInputFileBytes = 1ull << 30;  // 1 GiB

// Reads a whole file; refuses (InputError naming `what` and the path) a missing, unreadable,
// empty or over-large file.
std::vector<unsigned char> read_file(const std::string& path, const char* what,
                                     std::uint64_t max_bytes = kMaxInputFileBytes);

// Writes `bytes` to `path` atomically. Throws std::runtime_error naming the path on failure and
// leaves no temporary file behind.
void write_file_atomic(const std::string& path, const void* data, std::size_t size);
inline void write_file_atomic(const std::string& path, const std::string& text) {
  write_file_atomic(path, text.data(), text.size());
}

// An output written by a library that opens its file by name (a video encoder), made atomic: the
// writer writes temporary(), a new empty file beside `path` (".<name>.tmp-XXXXXX<suffix>", so that
// the suffix can keep the extension the writer picks its format by), listed for the signal handler
// as write_file_atomic's temporaries are; commit() renames it onto `path`. Destroyed uncommitted
// (an error, an interruption), it removes the temporary. Throws std::runtime_error naming `path`
// when its folder is missing or the temporary cannot be made, and from commit() when the rename
// fails (the temporary is then gone: a signal removed it, or it is removed).
class PendingFile {
 public:
  explicit PendingFile(const std::string& path, std::string_view suffix = "");
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& temporary() const { return temporary_; }
  bool committed() const { return committed_; }
  void commit();

 private:
  std::string path_, temporary_;
  int slot_ = -1;
  bool committed_ = false;
};

// Temporary files being written right now; the apps' signal handlers unlink them on SIGINT/SIGTERM.
// Async-signal-safe: a fixed table of paths, no allocation in the handler.
void remove_pending_temporaries_from_signal_handler();

}  // namespace ss
