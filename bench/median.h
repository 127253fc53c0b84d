// The statistic every bench table quotes: the median of repeated frame times.
#pragma once

#include <algorithm>
#include <vector>

namespace terra {

// The upper median (the middle one of an odd count); 0 for none.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace terra
