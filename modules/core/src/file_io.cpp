#include "ss/core/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "ss/core/check.hpp"

namespace ss {

std::vector<unsigned char> read_file(const std::string& path, const char* what,
                                     std::uint64_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail_input(what, path, "no such file");
  if (std::filesystem::is_directory(status)) fail_input(what, path, "is a directory, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_input(what, path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail_input(what, path, "not a regular file");
  }
  if (st.st_size == 0) {
    ::close(fd);
    fail_input(what, path, "file is empty (0 bytes)");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    fail_input(what, path,
               "file is " + std::to_string(st.st_size) + " bytes; the limit is " +
                   std::to_string(max_bytes));
  }
  std::vector<unsigned char> bytes(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail_input(what, path, "read failed");
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return bytes;
}

namespace {

// Paths of temporaries being written, for the signal handler. Fixed-size slots of char arrays so
// the handler needs neither locks nor allocation.
constexpr int kSlots = 16;
constexpr int kPathMax = 4096;
char g_pending[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];

int claim_slot(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_pending[i], path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

// Creates the hidden temporary beside `path` (its name ends in `suffix`, for writers that choose
// the format by the name) and returns its open descriptor; the one check of the output folder.
int create_temporary(const std::string& path, std::string_view suffix, std::string& tmp) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error("output '" + path + "': folder '" + dir.string() + "' does not exist");
  }
  tmp = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  tmp.append(suffix);
  const int fd = ::mkstemps(tmp.data(), static_cast<int>(suffix.size()));
  if (fd < 0) {
    throw std::runtime_error("output '" + path + "': cannot create a file there: " +
                             std::strerror(errno));
  }
  ::fchmod(fd, 0644);
  return fd;
}

}  // namespace

void remove_pending_temporaries_from_signal_handler() {
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i].load()) ::unlink(g_pending[i]);
  }
}

void write_file_atomic(const std::string& path, const void* data, std::size_t size) {
  std::string tmp;
  const int fd = create_temporary(path, "", tmp);
  const int slot = claim_slot(tmp);
  auto fail = [&](const std::string& why) {
    ::close(fd);
    ::unlink(tmp.c_str());
    release_slot(slot);
    throw std::runtime_error("output '" + path + "': " + why);
  };
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, p + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(std::string("write failed: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    release_slot(slot);
    throw std::runtime_error("output '" + path + "': close failed");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    release_slot(slot);
    throw std::runtime_error("output '" + path + "': rename failed: " + why);
  }
  release_slot(slot);
}

PendingFile::PendingFile(const std::string& path, std::string_view suffix) : path_(path) {
  std::string tmp;
  ::close(create_temporary(path, suffix, tmp));
  temporary_ = tmp;
  slot_ = claim_slot(temporary_);
}

PendingFile::~PendingFile() {
  if (!committed_) ::unlink(temporary_.c_str());
  release_slot(slot_);
}

void PendingFile::commit() {
  if (committed_) return;
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(temporary_.c_str());
    throw std::runtime_error("output '" + path_ + "': rename failed: " + why);
  }
  committed_ = true;
  release_slot(slot_);
  slot_ = -1;
}

}  // namespace ss
