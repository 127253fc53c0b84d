#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace terra {

void parallelRows(int rows, const std::function<void(int)>& fn) {
  std::atomic<int> next{0};
  const int n = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i)
    pool.emplace_back([&] {
      for (int r; (r = next.fetch_add(1)) < rows;) fn(r);
    });
  for (auto& t : pool) t.join();
}

}  // namespace terra
