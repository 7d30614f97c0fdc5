#pragma once
//! \file
//! Wall and CPU time of the stages that reports list.

#include <chrono>
#include <ctime>

namespace meshfit {

//! Seconds of wall time (steady clock) since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

//! Wall time and process CPU time (all threads: std::clock) since it was made or restarted. On a
//! shared machine the wall time grows with the load, the CPU time much less.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double wall_seconds() const { return seconds_since(wall); }
  double cpu_seconds() const { return static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC; }
  //! The wall seconds so far; then it starts again from now.
  double lap() {
    const double s = wall_seconds();
    *this = {};
    return s;
  }
};

}  // namespace meshfit
