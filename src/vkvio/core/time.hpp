// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <cstdint>

namespace vkvio {

/// Every timestamp in VkVIO is int64 nanoseconds, named `t_ns`.
using Timestamp = int64_t;

constexpr double ns_to_s(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }
constexpr int64_t s_to_ns(double t_s) { return static_cast<int64_t>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5)); }

/// Wall-clock stopwatch on the steady clock, reading in milliseconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void reset() { start_ = std::chrono::steady_clock::now(); }
  [[nodiscard]] double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace vkvio
