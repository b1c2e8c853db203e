// Timing helpers of the benchmarks: the calling thread's CPU time and the median of repetitions.
#pragma once
#include <algorithm>
#include <ctime>
#include <vector>

namespace talus::bench {

// CPU time of the calling thread, s
inline double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// the median (the upper one of an even count); 0 for none
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace talus::bench
