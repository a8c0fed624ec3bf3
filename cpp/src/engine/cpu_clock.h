// This thread's CPU time, for the profiling and benchmark hooks: on a shared machine a wall clock also
// counts the time the scheduler gives other processes, which makes code look slower and a peak look lower
// than the core is (docs/performance.md).
#pragma once

#include <time.h>

namespace swarm {

inline double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace swarm
