// Work on a thread of its own beside the work a result waits for, and waited for itself only much
// later (the coherent search's lit sphere, handed back after the sweep): run at a lower priority
// (nice 10), so that on a shared or busy machine it takes the time the waited-for threads leave
// instead of their cores. On an idle machine it still has a core to itself. What it computes does
// not change. Not for work waited for soon (the paper sheet at the write): other programs' threads
// would starve it and the wait would grow.
#pragma once

#if defined(__linux__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace ss {

// Lowers the calling thread's priority (Linux: its nice value, per thread); nothing elsewhere.
inline void lower_this_thread_priority() {
#if defined(__linux__)
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
#endif
}

}  // namespace ss
