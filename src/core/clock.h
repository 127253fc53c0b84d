// Wall-clock timing for the figures that --stats and the viewer's pacing report:
// milliseconds on the steady clock.
#pragma once

#include <chrono>

namespace terra {

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace terra
