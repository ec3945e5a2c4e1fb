// While a QuietStderrScope lives, file descriptor 2 points at /dev/null, so that a library's own
// complaints (libavformat's "moov atom not found", a decoder's warnings) do not add lines to an
// app's one-line error. It is the scope image loading uses around its decoders: one at a time in
// the process (a mutex), and a signal handler still reaches the real stderr through
// ss::stderr_fd_for_signal_handler() (ss/core/image_io.hpp).
#pragma once

#include <memory>

namespace ss {

class QuietStderrScope {
 public:
  QuietStderrScope();
  ~QuietStderrScope();
  QuietStderrScope(const QuietStderrScope&) = delete;
  QuietStderrScope& operator=(const QuietStderrScope&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ss
