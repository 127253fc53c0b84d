#include "terrain/masks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/parallel.h"

namespace terra {

namespace {
// Bump when bakeTerrainMasks changes what it computes.
constexpr int kMasksVersion = 2;
}  // namespace

TerrainMasks loadOrBakeTerrainMasks(const Heightfield& hf, const TerrainFrame& frame,
                                    bool* fromCache) {
  const double key[] = {
      double(kMasksVersion),  double(hf.contentHash >> 32), double(hf.contentHash & 0xffffffffu),
      frame.cellMetres.x,     frame.cellMetres.y,           frame.worldHeight(0.0f),
      frame.worldHeight(1.0f)};
  const std::string path =
      (std::filesystem::path(cacheDirectory()) /
       ("masks-v" + std::to_string(kMasksVersion) + "-" + hex64(fnv1a64(key, sizeof key)) + ".bin"))
          .string();
  TerrainMasks m;
  m.width = hf.width;
  m.height = hf.height;
  m.values.resize(size_t(hf.width) * hf.height);
  const bool hit = readCacheFile(path, m.values.data(), m.values.size() * sizeof(glm::vec3)) &&
                   std::all_of(m.values.begin(), m.values.end(), [](const glm::vec3& v) {
                     return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
                   });
  if (fromCache) *fromCache = hit;
  if (hit) return m;
  m = bakeTerrainMasks(hf, frame);
  writeCacheFile(path, m.values.data(), m.values.size() * sizeof(glm::vec3));
  return m;
}

TerrainMasks bakeTerrainMasks(const Heightfield& hf, const TerrainFrame& frame) {
  TerrainMasks m;
  m.width = hf.width;
  m.height = hf.height;
  const size_t n = size_t(hf.width) * hf.height;
  m.values.assign(n, glm::vec3(0.0f));
  auto height = [&](int x, int z) {
    x = std::clamp(x, 0, hf.width - 1);
    z = std::clamp(z, 0, hf.height - 1);
    return frame.worldHeight(hf.at(x, z));
  };
  const double cx = frame.cellMetres.x, cz = frame.cellMetres.y;
  parallelRows(hf.height, [&](int z) {
    for (int x = 0; x < hf.width; ++x) {
      const double h = height(x, z);
      const double curvature = (height(x - 1, z) + height(x + 1, z) - 2.0 * h) / cx +
                               (height(x, z - 1) + height(x, z + 1) - 2.0 * h) / cz;
      m.values[size_t(z) * hf.width + x].x = float(std::clamp(curvature, -60000.0, 60000.0));
    }
  });

  // D8: each sample passes all that drains into it (itself included) to its steepest
  // lower neighbour; pits and flats keep theirs. A sample is passed on once every sample
  // that drains into it has been: a topological order of the receivers (Kahn 1962; as
  // Braun & Willett 2013 order them for erosion), O(N), where sorting the samples by
  // height was O(N log N) and read the map at random. The areas are whole counts, exact
  // in any order of summing.
  std::vector<int32_t> receiver(n, -1);
  const double diagonal = std::hypot(cx, cz);
  parallelRows(hf.height, [&](int z) {
    for (int x = 0; x < hf.width; ++x) {
      const double h = frame.worldHeight(hf.at(x, z));
      double steepest = 0.0;
      int32_t target = -1;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, nz = z + dz;
          if ((dx == 0 && dz == 0) || nx < 0 || nz < 0 || nx >= hf.width || nz >= hf.height)
            continue;
          const double run = dx == 0 ? cz : (dz == 0 ? cx : diagonal);
          const double drop = (h - frame.worldHeight(hf.at(nx, nz))) / run;
          if (drop > steepest) steepest = drop, target = nz * hf.width + nx;
        }
      receiver[size_t(z) * hf.width + x] = target;
    }
  });
  std::vector<uint8_t> donors(n, 0);  // at most 8
  constexpr uint8_t kPassedOn = 0xff;
  for (int32_t r : receiver)
    if (r >= 0) ++donors[size_t(r)];
  // From each sample that nothing drains into, down its receivers for as long as each
  // receiver has heard from all its donors: every sample is passed on exactly once.
  std::vector<uint32_t> area(n, 1u);
  for (size_t i = 0; i < n; ++i) {
    if (donors[i] != 0) continue;
    for (size_t j = i; receiver[j] >= 0;) {
      const size_t r = size_t(receiver[j]);
      area[r] += area[j];
      if (--donors[r] != 0) break;
      donors[r] = kPassedOn;  // not a start of its own when the outer loop reaches it
      j = r;
    }
  }
  // Each buffer goes as soon as it is done with: at 8193^2 they are 0.3 GB apiece.
  donors = {};
  receiver = {};
  const double norm = 1.0 / std::log2(1.0 + double(n));
  std::vector<float> flow(n);
  for (size_t i = 0; i < n; ++i) flow[i] = float(std::log2(1.0 + double(area[i])) * norm);
  area = {};
  std::vector<float> widened(n);
  // A channel is one sample wide, and the footprint's mip average would thin it away: it
  // is widened by a 5x5 maximum (separable), as a valley floor is wider than its stream.
  auto widen = [&](int dx, int dz) {
    parallelRows(hf.height, [&](int z) {
      for (int x = 0; x < hf.width; ++x) {
        float v = 0.0f;
        for (int k = -2; k <= 2; ++k) {
          const int sx = std::clamp(x + k * dx, 0, hf.width - 1);
          const int sz = std::clamp(z + k * dz, 0, hf.height - 1);
          v = std::max(v, flow[size_t(sz) * hf.width + sx]);
        }
        widened[size_t(z) * hf.width + x] = v;
      }
    });
    flow.swap(widened);
  };
  widen(1, 0);
  widen(0, 1);
  for (size_t i = 0; i < n; ++i) m.values[i].y = flow[i];
  parallelRows(hf.height, [&](int z) {
    for (int x = 0; x < hf.width; ++x)
      m.values[size_t(z) * hf.width + x].z =
          float(skyVisibilityAt(hf, frame, frame.minCorner.x + x * cx, frame.minCorner.y + z * cz));
  });
  return m;
}

double skyVisibilityAt(const Heightfield& hf, const TerrainFrame& frame, double x, double z) {
  // The 6 directions, i pi / 3 + 0.3 radians from +x towards +z, as in lighting/ao.glsl.
  static const std::array<glm::dvec2, 6> kDirections = [] {
    std::array<glm::dvec2, 6> d;
    for (int i = 0; i < 6; ++i) {
      const double a = i * (std::numbers::pi / 3.0) + 0.3;
      d[size_t(i)] = {std::cos(a), std::sin(a)};
    }
    return d;
  }();
  const double cell = std::min(frame.cellMetres.x, frame.cellMetres.y);
  // In the grid's own units: cells along x and z, and sample values v.
  const double gx = (x - frame.minCorner.x) / frame.cellMetres.x;
  const double gz = (z - frame.minCorner.y) / frame.cellMetres.y;
  const double v = gridHeight(hf, gx, gz);
  double occlusion = 0.0;
  for (const glm::dvec2& d : kDirections) {
    double horizon = 0.0;
    for (double cells : {3.0, 12.0}) {
      const double r = cell * cells;
      const double rise =
          (gridHeight(hf, gx + d.x * r / frame.cellMetres.x, gz + d.y * r / frame.cellMetres.y) -
           v) *
          frame.heightScale;
      horizon = std::max(horizon, rise / std::sqrt(rise * rise + r * r));
    }
    occlusion += horizon;
  }
  return std::clamp(1.0 - occlusion / 6.0, 0.0, 1.0);
}

}  // namespace terra
