#include "core/memory.h"

#include <unistd.h>

#include <cstdio>

namespace terra {

double residentMebibytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  unsigned long sizePages = 0, residentPages = 0;
  const int read = std::fscanf(f, "%lu %lu", &sizePages, &residentPages);
  std::fclose(f);
  if (read != 2) return 0.0;
  return double(residentPages) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace terra
