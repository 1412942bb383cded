// SPDX-License-Identifier: BSD-3-Clause
// What the benchmarks report about the machine they ran on: the process's CPU time, the load
// average and the CPU's name (Linux /proc). Header-only: each benchmark is one executable.
#pragma once

#include <ctime>
#include <fstream>
#include <string>

namespace vkvio::bench {

/// CPU time of the whole process (all threads), ms: less sensitive than wall time to other load.
inline double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// The 1-minute load average; -1 when /proc/loadavg cannot be read.
inline double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return load;
}

/// /proc/cpuinfo's first "model name".
inline std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown CPU";
}

}  // namespace vkvio::bench
