// Whole-file reads with a size limit, and atomic writes (temporary file in the same folder, then
// rename), so that an output is either complete or absent, never half-written.
#pragma once

#include <cstdint>
#include <string>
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

// Temporary files being written right now; the apps' signal handlers unlink them on SIGINT/SIGTERM.
// Async-signal-safe: a fixed table of paths, no allocation in the handler.
void remove_pending_temporaries_from_signal_handler();

}  // namespace ss
