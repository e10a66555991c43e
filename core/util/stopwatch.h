#pragma once

#include <chrono>

namespace tessera {

// Wall time in seconds since `start`, for the timings jobs report.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace tessera
