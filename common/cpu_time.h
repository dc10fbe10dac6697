#pragma once

// Per-thread CPU time, for timings that runs in parallel can compare.

#include <time.h>

namespace warmstart {

// CPU time consumed by the calling thread, in milliseconds (for timings that parallel runs
// can compare).
inline double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

}  // namespace warmstart
