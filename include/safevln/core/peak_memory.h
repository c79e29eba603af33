// The process's peak resident memory, for the "peak memory" every run reports.
#pragma once

#include <sys/resource.h>

namespace safevln {

// getrusage's ru_maxrss (KiB on Linux) in MiB; 0 when the call fails.
inline double PeakMemoryMiB() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace safevln
