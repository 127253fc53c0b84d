// Helpers shared by the test executables.
#pragma once

#include <filesystem>
#include <random>
#include <string>

#include "core/image_io.h"
#include "terrain/heightfield.h"

namespace terra::test {

// A fresh, empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("terramarch-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string sourcePath(const std::string& rel) {
  return std::string(TERRAMARCH_SOURCE_DIR) + "/" + rel;
}
inline std::string sharedAsset(const std::string& rel) {
  return std::string(TERRAMARCH_SHARED_ASSETS) + "/" + rel;
}
inline bool haveSharedAsset(const std::string& rel) {
  return std::filesystem::exists(sharedAsset(rel));
}

// Random but reproducible rough terrain: a few octaves of value noise.
inline Heightfield randomHeightfield(int w, int h, uint32_t seed, int octaves = 4) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Heightfield hf = makeFlatHeightfield(w, h, 0.0f);
  float amp = 0.5f;
  for (int o = 0; o < octaves; ++o) {
    const int step = std::max(1, (w - 1) >> (o + 1));
    const int gw = (w - 1) / step + 2, gh = (h - 1) / step + 2;
    std::vector<float> grid(size_t(gw) * gh);
    for (float& g : grid) g = u(rng);
    for (int z = 0; z < h; ++z)
      for (int x = 0; x < w; ++x) {
        float fx = float(x) / float(step), fz = float(z) / float(step);
        int ix = int(fx), iz = int(fz);
        float tx = fx - float(ix), tz = fz - float(iz);
        auto g = [&](int a, int b) {
          return grid[size_t(std::min(b, gh - 1)) * gw + std::min(a, gw - 1)];
        };
        float v = (g(ix, iz) * (1 - tx) + g(ix + 1, iz) * tx) * (1 - tz) +
                  (g(ix, iz + 1) * (1 - tx) + g(ix + 1, iz + 1) * tx) * tz;
        hf.values[size_t(z) * w + x] += amp * v;
      }
    amp *= 0.5f;
  }
  hf.source = "random-" + std::to_string(seed);
  hf.rehash();
  return hf;
}

inline void writeHeightfieldPng16(const std::string& path, const Heightfield& hf) {
  Image img;
  img.width = hf.width;
  img.height = hf.height;
  img.channels = 1;
  img.pixels = hf.values;
  writePng16(path, img);
}

}  // namespace terra::test
