#pragma once
// CPU time of the calling thread, for per-node accounting (robot graph) and
// for benchmarks on a shared machine: what the work cost, however often the
// thread was preempted (wall-clock time would measure the other processes).

#include <time.h>

namespace aploop {

/// Seconds of CPU this thread has used (CLOCK_THREAD_CPUTIME_ID).
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace aploop
