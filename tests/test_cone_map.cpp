// Cone maps: the fast bake equals brute force exactly, the cones are conservative
// under the bilinear surface, and the cache returns what was baked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "terrain/cone_map.h"
#include "terrain/surface.h"
#include "test_util.h"

using namespace terra;

namespace {

// Theta(N^4) definition of the ratio, straight from the header's statement.
ConeMap bruteForce(const Heightfield& hf) {
  const int nx = hf.cellsX(), nz = hf.cellsZ();
  auto cellMax = [&](int x, int z) {
    return std::max({hf.at(x, z), hf.at(x + 1, z), hf.at(x, z + 1), hf.at(x + 1, z + 1)});
  };
  ConeMap cm;
  cm.width = nx;
  cm.height = nz;
  cm.data.resize(size_t(nx) * nz * 2);
  for (int cz = 0; cz < nz; ++cz)
    for (int cx = 0; cx < nx; ++cx) {
      float apex = -INFINITY;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx)
          if (cx + dx >= 0 && cx + dx < nx && cz + dz >= 0 && cz + dz < nz)
            apex = std::max(apex, cellMax(cx + dx, cz + dz));
      double best = ConeMap::kMaxRatio;
      for (int z = 0; z < nz; ++z)
        for (int x = 0; x < nx; ++x) {
          float m = cellMax(x, z);
          if (m <= apex) continue;
          double gx = std::max({0, x - (cx + 1), cx - (x + 1)});
          double gz = std::max({0, z - (cz + 1), cz - (z + 1)});
          best = std::min(best, std::sqrt(gx * gx + gz * gz) / double(m - apex));
        }
      cm.data[(size_t(cz) * nx + cx) * 2] = float(best);
      cm.data[(size_t(cz) * nx + cx) * 2 + 1] = apex;
    }
  return cm;
}

double bilinearV(const Heightfield& hf, double gx, double gz) {
  gx = std::clamp(gx, 0.0, double(hf.cellsX()));
  gz = std::clamp(gz, 0.0, double(hf.cellsZ()));
  int cx = std::min(int(gx), hf.cellsX() - 1), cz = std::min(int(gz), hf.cellsZ() - 1);
  glm::dvec4 h(hf.at(cx, cz), hf.at(cx + 1, cz), hf.at(cx, cz + 1), hf.at(cx + 1, cz + 1));
  return surface::patchHeight(h, {gx - cx, gz - cz});
}

}  // namespace

TEST(ConeMap, FastBakeEqualsBruteForce) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    Heightfield hf = test::randomHeightfield(seed == 3 ? 29 : 33, seed == 2 ? 17 : 33, seed, 5);
    ConeMap fast = bakeConeMap(hf, 2);
    ConeMap slow = bruteForce(hf);
    ASSERT_EQ(fast.data.size(), slow.data.size());
    for (size_t i = 0; i < fast.data.size(); i += 2) {
      EXPECT_EQ(fast.data[i + 1], slow.data[i + 1]);
      // Same formula; the fast bake rounds the float down, never up.
      EXPECT_LE(fast.data[i], slow.data[i] * (1.0f + 1e-6f)) << i;
      EXPECT_NEAR(fast.data[i], slow.data[i], slow.data[i] * 1e-6f + 1e-12f) << i;
    }
  }
}

// The bake's cap on each cell's search: cut short, a cell's ratio is never wider than
// the exact one (the cones stay safe), and the best-first search that takes over keeps
// it near the exact one once the cap allows a few expansions a level (this map has 6).
TEST(ConeMap, ACappedSearchStaysConservativeAndClose) {
  Heightfield hf = test::randomHeightfield(65, 65, 4, 6);
  const ConeMap exact = bruteForce(hf);
  for (int cap : {1, 24, 0}) {
    const ConeMap capped = bakeConeMap(hf, 2, {}, cap);
    double kept = 0.0;
    int bounded = 0, narrower = 0;
    for (size_t i = 0; i < exact.data.size(); i += 2) {
      ASSERT_EQ(capped.data[i + 1], exact.data[i + 1]);
      ASSERT_LE(capped.data[i], exact.data[i] * (1.0f + 1e-6f))
          << "cap " << cap << ", cell " << i / 2;
      if (exact.data[i] >= ConeMap::kMaxRatio || exact.data[i] == 0.0f) continue;
      kept += capped.data[i] / exact.data[i];
      ++bounded;
      narrower += capped.data[i] < exact.data[i] * (1.0f - 1e-6f);
    }
    ASSERT_GT(bounded, 1000);
    kept /= bounded;
    if (cap == 1)
      EXPECT_GT(narrower, bounded * 9 / 10) << "a cap of 1 cuts nearly every search short";
    if (cap == 24) EXPECT_GT(kept, 0.95) << "best first keeps the cut-short ratios near the exact";
    if (cap == 0) EXPECT_GT(kept, 0.999) << "the default cap (96 here) barely narrows a cone";
  }
}

TEST(ConeMap, ConesAreConservativeUnderTheBilinearSurface) {
  // No point of a cell's cone (apex at the cell's 3x3 maximum, opening upward with the
  // baked ratio) lies under the surface.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (uint32_t seed : {5u, 6u}) {
    Heightfield hf = test::randomHeightfield(65, 49, seed, 6);
    ConeMap cm = bakeConeMap(hf);
    int tested = 0;
    for (int i = 0; i < 200000; ++i) {
      int cx = int(u(rng) * cm.width) % cm.width, cz = int(u(rng) * cm.height) % cm.height;
      double ratio = cm.ratio(cx, cz), apex = cm.apex(cx, cz);
      if (ratio >= ConeMap::kMaxRatio) continue;
      double px = cx + u(rng), pz = cz + u(rng);
      double r = u(rng) * 40.0;  // horizontal distance, cells
      double a = u(rng) * 6.283185307179586;
      double qx = px + r * std::cos(a), qz = pz + r * std::sin(a);
      if (qx < 0 || qz < 0 || qx > hf.cellsX() || qz > hf.cellsZ()) continue;
      double coneHeight = apex + r / ratio;  // the cone's surface above q
      ASSERT_LE(bilinearV(hf, qx, qz), coneHeight + 1e-6) << "cell " << cx << "," << cz;
      ++tested;
    }
    EXPECT_GT(tested, 50000);
  }
}

TEST(ConeMap, FlatMapHasUnboundedCones) {
  ConeMap cm = bakeConeMap(makeFlatHeightfield(9, 9, 0.5f));
  for (int z = 0; z < cm.height; ++z)
    for (int x = 0; x < cm.width; ++x) EXPECT_EQ(cm.ratio(x, z), ConeMap::kMaxRatio);
}

// Relaxed cones: on a tilted plane no ray can cross the surface twice, so every cone
// is unbounded (where the conservative ones are not); beside a wall on flat ground, a
// ray heading for the apex would cross it twice, so the wall bounds the cone as it
// bounds the conservative one.
TEST(RelaxedConeMap, TiltedPlaneIsUnboundedAndAWallBoundsIt) {
  Heightfield plane = makeFlatHeightfield(33, 33, 0.0f);
  for (int z = 0; z < 33; ++z)
    for (int x = 0; x < 33; ++x)
      plane.values[size_t(z) * 33 + x] = 0.01f * float(x) + 0.005f * float(z);
  const ConeMap relaxed = bakeRelaxedConeMap(plane, 2), conservative = bakeConeMap(plane, 2);
  for (int z = 0; z < relaxed.height; ++z)
    for (int x = 0; x < relaxed.width; ++x) {
      EXPECT_EQ(relaxed.ratio(x, z), ConeMap::kMaxRatio) << x << "," << z;
      EXPECT_NEAR(relaxed.apex(x, z), 0.01f * (x + 0.5f) + 0.005f * (z + 0.5f), 1e-6);
    }
  EXPECT_LT(conservative.ratio(3, 3), 1e4f);

  // A wall along z at x = 16, 0.8 above flat ground: from cell (4, 16), 11.5 cells off,
  // the cone must not hold it. (The probes go in 16 directions and, past 4 cells, every
  // eighth of the distance, so the ratio comes within their spacing of 11.5 / 0.8.)
  Heightfield wall = makeFlatHeightfield(33, 33, 0.1f);
  for (int z = 0; z < 33; ++z) wall.values[size_t(z) * 33 + 16] = 0.9f;
  const ConeMap cones = bakeRelaxedConeMap(wall, 2);
  EXPECT_LT(cones.ratio(4, 16), 1.5f * 11.5f / 0.8f);
  EXPECT_GT(cones.ratio(4, 16), 0.5f * 11.5f / 0.8f);
  EXPECT_FLOAT_EQ(cones.apex(4, 16), 0.1f);
}

TEST(ConeMap, CacheReturnsTheBake) {
  test::TempDir dir;
  setenv("TERRAMARCH_CACHE_DIR", dir.path().c_str(), 1);
  Heightfield hf = test::randomHeightfield(40, 30, 8);
  ConeMapLoad first = loadOrBakeConeMap(hf);
  ConeMapLoad second = loadOrBakeConeMap(hf);
  unsetenv("TERRAMARCH_CACHE_DIR");
  EXPECT_FALSE(first.fromCache);
  EXPECT_TRUE(second.fromCache);
  EXPECT_EQ(first.cachePath, second.cachePath);
  EXPECT_EQ(first.map.data, second.map.data);
}
