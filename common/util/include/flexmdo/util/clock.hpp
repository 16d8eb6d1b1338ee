#pragma once
#include <chrono>
#include <cstdint>

namespace flexmdo {

/// Wall-clock time in nanoseconds since the Unix epoch (for message stamps).
inline std::int64_t unix_time_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Seconds as a steady-clock duration.
inline std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace flexmdo
