#include "terrain/max_mip.h"

#include <algorithm>

#include "core/error.h"

namespace terra {

namespace {

int nextPowerOfTwo(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

}  // namespace

int maxMipTopLevel(int cellsX, int cellsZ) {
  int level = 0;
  while ((1 << level) < std::max(cellsX, cellsZ)) ++level;
  return level;
}

MaxMip buildMaxMip(const Heightfield& hf) {
  TM_CHECK(hf.width >= 2 && hf.height >= 2);
  MaxMip m;
  m.cellsX = hf.cellsX();
  m.cellsZ = hf.cellsZ();
  MaxMip::Level base;
  base.width = nextPowerOfTwo(m.cellsX);
  base.height = nextPowerOfTwo(m.cellsZ);
  base.values.assign(size_t(base.width) * base.height, MaxMip::kEmpty);
  for (int z = 0; z < m.cellsZ; ++z)
    for (int x = 0; x < m.cellsX; ++x)
      base.values[size_t(z) * base.width + x] =
          std::max({hf.at(x, z), hf.at(x + 1, z), hf.at(x, z + 1), hf.at(x + 1, z + 1)});
  m.levels.push_back(std::move(base));
  while (m.levels.back().width > 1 || m.levels.back().height > 1) {
    const MaxMip::Level& below = m.levels.back();
    MaxMip::Level up;
    up.width = std::max(1, below.width / 2);
    up.height = std::max(1, below.height / 2);
    up.values.resize(size_t(up.width) * up.height);
    for (int z = 0; z < up.height; ++z)
      for (int x = 0; x < up.width; ++x) {
        float v = MaxMip::kEmpty;
        for (int dz = 0; dz < 2; ++dz)
          for (int dx = 0; dx < 2; ++dx) {
            const int bx = std::min(2 * x + dx, below.width - 1);
            const int bz = std::min(2 * z + dz, below.height - 1);
            v = std::max(v, below.at(bx, bz));
          }
        up.values[size_t(z) * up.width + x] = v;
      }
    m.levels.push_back(std::move(up));
  }
  TM_CHECK(int(m.levels.size()) == maxMipTopLevel(m.cellsX, m.cellsZ) + 1);
  return m;
}

}  // namespace terra
