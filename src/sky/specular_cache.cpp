#include "sky/specular_cache.h"

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/image_io.h"

namespace terra {

int specularLevels(int size) {
  return std::max(1, mipLevelCount(size) - 2);
}

size_t specularChainHalfs(int size, int levels) {
  size_t total = 0;
  for (int l = 0; l < levels; ++l) total += size_t(size >> l) * size_t(size >> l) * 6 * 4;
  return total;
}

std::string specularCachePath(uint64_t skyHash, int size) {
  return (std::filesystem::path(cacheDirectory()) /
          ("sky-ggx-v" + std::to_string(kPrefilterVersion) + "-" + std::to_string(kSpecularSize) +
           "-" + std::to_string(kPrefilterSamples) + "-" + hex64(skyHash ^ uint64_t(size)) +
           ".bin"))
      .string();
}

bool readSpecularCache(const std::string& path, std::vector<uint16_t>& data) {
  return readCacheFile(path, data.data(), data.size() * sizeof(uint16_t));
}

void writeSpecularCache(const std::string& path, const std::vector<uint16_t>& data) {
  writeCacheFile(path, data.data(), data.size() * sizeof(uint16_t));
}

}  // namespace terra
