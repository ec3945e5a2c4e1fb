// Cooperative cancellation: the apps' SIGINT/SIGTERM handler raises a flag, long loops (per row)
// call throw_if_cancelled(), and the app unwinds, removes its temporaries and exits promptly.
#pragma once

#include <atomic>

#include "ss/core/check.hpp"

namespace ss {

inline std::atomic<bool>& cancel_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void request_cancel() { cancel_flag().store(true, std::memory_order_relaxed); }
inline bool cancelled() { return cancel_flag().load(std::memory_order_relaxed); }
inline void throw_if_cancelled() {
  if (cancelled()) throw Cancelled();
}

}  // namespace ss
