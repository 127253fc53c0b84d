// The exact CPU reference against analytic answers: a flat plane, a tilted plane, an
// L1 pyramid (whose faces the bilinear patches reproduce exactly), and degenerate rays.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <cstdlib>
#include <random>

#include "terrain/masks.h"
#include "terrain/reference.h"
#include "terrain/surface.h"
#include "test_util.h"

using namespace terra;

namespace {

TerrainDesc squareDesc(double size, double lo, double hi) {
  TerrainDesc d;
  d.sizeMetres = {size, size};
  d.centreMetres = {0.0, 0.0};
  d.heightRangeMetres = {lo, hi};
  return d;
}

glm::dvec3 randomDownward(std::mt19937& rng, double minDown = 0.05) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (true) {
    glm::dvec3 d(u(rng), u(rng), u(rng));
    double len = glm::length(d);
    if (len < 1e-3 || len > 1.0) continue;
    d /= len;
    if (d.y < -minDown) return d;
  }
}

}  // namespace

TEST(Reference, FlatPlaneHitDistanceIsExact) {
  Heightfield hf = makeFlatHeightfield(65, 65, 0.25f);
  TerrainDesc desc = squareDesc(1000.0, 0.0, 400.0);  // plane at 100 m
  desc.edge = TerrainEdge::Void;
  TerrainFrame f = TerrainFrame::from(desc, hf);
  std::mt19937 rng(1);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    glm::dvec3 o(0.0, 300.0, 0.0);
    glm::dvec3 d = randomDownward(rng);
    double tPlane = (100.0 - o.y) / d.y;
    glm::dvec3 p = o + d * tPlane;
    RayHit h = intersectTerrainReference(hf, f, o, d);
    bool inside = std::abs(p.x) <= 500.0 && std::abs(p.z) <= 500.0;
    ASSERT_EQ(h.hit, inside) << i;
    if (h.hit) {
      ++hits;
      EXPECT_NEAR(h.t, tPlane, 1e-12 * tPlane);
    }
  }
  EXPECT_GT(hits, 500);
}

TEST(Reference, SkirtApronIsThePlaneAtTheLowestHeight) {
  // Beyond the map the skirt's apron lies at the box's floor; every downward ray hits.
  Heightfield hf = makeFlatHeightfield(17, 17, 0.25f);
  hf.values[5 * 17 + 7] = 0.75f;  // a peak: the floor is the lowest sample, not the highest
  TerrainDesc desc = squareDesc(1000.0, 0.0, 400.0);
  ASSERT_EQ(desc.edge, TerrainEdge::Skirt) << "the default edge";
  TerrainFrame f = TerrainFrame::from(desc, hf);
  EXPECT_NEAR(f.boxMin.y, 100.0, 1e-2);
  std::mt19937 rng(2);
  int onApron = 0;
  for (int i = 0; i < 2000; ++i) {
    glm::dvec3 o(700.0, 300.0, -200.0);  // outside the map, above the apron
    glm::dvec3 d = randomDownward(rng);
    RayHit h = intersectTerrainReference(hf, f, o, d);
    ASSERT_TRUE(h.hit) << i;
    if (!h.onApron) continue;
    ++onApron;
    const double tFloor = (f.boxMin.y - o.y) / d.y;
    EXPECT_NEAR(h.t, tFloor, 1e-12 * tFloor) << i;
    const glm::dvec3 p = o + d * h.t;
    EXPECT_FALSE(std::abs(p.x) < 499.0 && std::abs(p.z) < 499.0) << "apron inside the map " << i;
    EXPECT_EQ(referenceNormal(hf, f, h), glm::dvec3(0.0, 1.0, 0.0));
  }
  EXPECT_GT(onApron, 1000);
  // Upward rays miss; a ray starting in the ground beyond the map hits where it starts;
  // a horizontal ray from outside below the border meets the map's wall.
  EXPECT_FALSE(intersectTerrainReference(hf, f, {700.0, 300.0, 0.0}, {0.0, 1.0, 0.0}).hit);
  RayHit buried = intersectTerrainReference(hf, f, {700.0, 50.0, 0.0}, {0.0, 1.0, 0.0}, 2.0);
  EXPECT_TRUE(buried.hit && buried.onApron && buried.t == 2.0);
  RayHit wall = intersectTerrainReference(hf, f, {-700.0, 99.998, 3.0}, {1.0, 0.0, 0.0});
  EXPECT_TRUE(wall.hit && !wall.onApron);
  EXPECT_NEAR(wall.t, 200.0, 1e-9);
  desc.edge = TerrainEdge::Void;
  EXPECT_FALSE(intersectTerrainReference(hf, TerrainFrame::from(desc, hf), {700.0, 300.0, 0.0},
                                         glm::normalize(glm::dvec3(1.0, -1.0, 0.0)))
                   .hit);
}

TEST(Reference, SampleSlopesAreExactOnAPlane) {
  // h = 0.3 x - 0.1 z + 50 metres: central and one-sided differences are exact.
  const int n = 9;
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  TerrainDesc desc = squareDesc(80.0, 0.0, 100.0);  // 10 m cells, 100 m per unit
  TerrainFrame f = TerrainFrame::from(desc, hf);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      const double wx = f.minCorner.x + x * 10.0, wz = f.minCorner.y + z * 10.0;
      hf.values[size_t(z) * n + x] = float((0.3 * wx - 0.1 * wz + 50.0) / 100.0);
    }
  const std::vector<glm::vec2> slopes = sampleSlopes(hf, f);
  ASSERT_EQ(slopes.size(), size_t(n * n));
  for (const glm::vec2& s : slopes) {
    EXPECT_NEAR(s.x, 0.3, 1e-5);
    EXPECT_NEAR(s.y, -0.1, 1e-5);
  }
}

TEST(Reference, TiltedPlaneHitDistanceIsExact) {
  // h(x, z) = 0.3 x + 0.1 z + 50 sampled on the grid; bilinear reproduces a plane exactly.
  const int n = 41;
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  TerrainFrame f0 = TerrainFrame::from(squareDesc(400.0, 0.0, 1.0), hf);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      double wx = f0.minCorner.x + x * f0.cellMetres.x, wz = f0.minCorner.y + z * f0.cellMetres.y;
      hf.values[size_t(z) * n + x] = float(0.3 * wx + 0.1 * wz + 50.0);
    }
  hf.rehash();
  TerrainFrame f = TerrainFrame::from(squareDesc(400.0, 0.0, 1.0), hf);  // raw metres
  const glm::dvec3 normal = glm::normalize(glm::dvec3(-0.3, 1.0, -0.1));
  std::mt19937 rng(2);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    glm::dvec3 o(0.0, 400.0, 0.0);
    glm::dvec3 d = randomDownward(rng, 0.2);
    // Plane: y - 0.3x - 0.1z - 50 = 0, evaluated with the floats the map stores.
    double denom = d.y - 0.3 * d.x - 0.1 * d.z;
    double t = -(o.y - 0.3 * o.x - 0.1 * o.z - 50.0) / denom;
    glm::dvec3 p = o + d * t;
    if (std::abs(p.x) > 199.0 || std::abs(p.z) > 199.0) continue;
    RayHit h = intersectTerrainReference(hf, f, o, d);
    ASSERT_TRUE(h.hit) << i;
    ++hits;
    // Float storage of the samples limits agreement to about 1e-5 m in height.
    EXPECT_NEAR(h.t, t, 1e-4 / std::abs(denom)) << i;
    EXPECT_NEAR(glm::dot(referenceNormal(hf, f, h), normal), 1.0, 1e-6);
  }
  EXPECT_GT(hits, 300);
}

TEST(Reference, PyramidHitDistanceIsExact) {
  // h = H - s (|x| + |z|) on a grid with samples on the axes: each cell is planar.
  const int n = 65;
  const double R = 320.0, s = 0.5, H = 2.0 * s * R;
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  TerrainFrame f0 = TerrainFrame::from(squareDesc(2 * R, 0.0, 1.0), hf);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      double wx = f0.minCorner.x + x * f0.cellMetres.x, wz = f0.minCorner.y + z * f0.cellMetres.y;
      hf.values[size_t(z) * n + x] = float(H - s * (std::abs(wx) + std::abs(wz)));
    }
  hf.rehash();
  TerrainFrame f = TerrainFrame::from(squareDesc(2 * R, 0.0, 1.0), hf);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    glm::dvec3 o(u(rng) * 600.0, 500.0 + 200.0 * u(rng), u(rng) * 600.0);
    glm::dvec3 target(u(rng) * R * 0.5, 0.0, u(rng) * R * 0.5);
    glm::dvec3 d = glm::normalize(target - o);
    // Analytic: the box's side wall if the ray enters it under the surface, else the
    // first face plane crossing whose point lies in that face's quadrant.
    double best = INFINITY;
    double tIn, tOut;
    ASSERT_TRUE(rayBox(o, d, f.boxMin, f.boxMax, tIn, tOut));
    glm::dvec3 entry = o + d * tIn;
    if (tIn > 0 && entry.y <= H - s * (std::abs(entry.x) + std::abs(entry.z))) best = tIn;
    for (int sx : {-1, 1})
      for (int sz : {-1, 1}) {
        double denom = d.y + s * (sx * d.x + sz * d.z);
        if (std::abs(denom) < 1e-12) continue;
        double t = (H - o.y - s * (sx * o.x + sz * o.z)) / denom;
        glm::dvec3 p = o + d * t;
        if (t > 0 && sx * p.x >= -1e-9 && sz * p.z >= -1e-9 && std::abs(p.x) <= R &&
            std::abs(p.z) <= R)
          best = std::min(best, t);
      }
    RayHit h = intersectTerrainReference(hf, f, o, d);
    ASSERT_TRUE(std::isfinite(best)) << i;
    ASSERT_TRUE(h.hit) << i;
    EXPECT_NEAR(h.t, best, 1e-4) << i;
  }
}

TEST(Reference, AxisAlignedAndDegenerateRaysGiveNoNaN) {
  Heightfield hf = test::randomHeightfield(33, 33, 9);
  TerrainFrame f = TerrainFrame::from(squareDesc(320.0, 0.0, 100.0), hf);
  // Straight down: t is the height difference.
  for (double x : {-150.0, -10.0, 0.0, 37.5, 159.9}) {
    glm::dvec3 o(x, 500.0, x * 0.5);
    RayHit h = intersectTerrainReference(hf, f, o, {0.0, -1.0, 0.0});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 500.0 - surfaceHeight(hf, f, o.x, o.z), 1e-9);
  }
  // Exactly horizontal above everything: a miss. Horizontal below the surface: a hit
  // at the ray's start.
  EXPECT_FALSE(intersectTerrainReference(hf, f, {-400.0, 150.0, 3.0}, {1.0, 0.0, 0.0}).hit);
  const double startY = 0.5 * (surfaceHeight(hf, f, 0.0, 0.0) + f.boxMin.y);
  RayHit under = intersectTerrainReference(hf, f, {0.0, startY, 0.0}, {0.0, 0.0, 1.0});
  ASSERT_TRUE(under.hit);
  EXPECT_EQ(under.t, 0.0);
  for (glm::dvec3 d :
       {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0)}) {
    RayHit h = intersectTerrainReference(hf, f, {3.0, 40.0, -7.0}, d);
    EXPECT_FALSE(std::isnan(h.t));
  }
}

TEST(Surface, PatchFirstHitMatchesDenseSampling) {
  // The per-cell quadratic against brute force on random patches and rays.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int roots = 0;
  for (int i = 0; i < 20000; ++i) {
    glm::dvec4 h(u(rng), u(rng), u(rng), u(rng));
    glm::dvec2 uv0(u(rng), u(rng));
    glm::dvec2 duv((u(rng) - 0.5) * 2.0, (u(rng) - 0.5) * 2.0);
    double y0 = 1.0 + u(rng) * 0.2, dy = -u(rng) * 2.0, len = 1.0;
    double s = surface::patchFirstHit(h, uv0, duv, y0, dy, len);
    // Dense scan for the first sign change.
    double first = -1.0;
    const int N = 4000;
    for (int k = 0; k <= N; ++k) {
      double t = len * k / N;
      if (surface::patchHeight(h, uv0 + duv * t) - (y0 + dy * t) >= 0.0) {
        first = t;
        break;
      }
    }
    if (first < 0.0) {
      // No sample found it; a true root can hide only within one scan step of a tangency.
      if (s >= 0.0) {
        double f = surface::patchHeight(h, uv0 + duv * s) - (y0 + dy * s);
        EXPECT_NEAR(f, 0.0, 1e-9);
      }
    } else {
      ASSERT_GE(s, 0.0) << i;
      EXPECT_LE(s, first + 1e-12);
      EXPECT_GE(s, first - len / N - 1e-12);
      ++roots;
    }
  }
  EXPECT_GT(roots, 1000);
}

TEST(Masks, TheCacheReturnsTheBakeAndKeysTheFrame) {
  test::TempDir dir;
  setenv("TERRAMARCH_CACHE_DIR", dir.path().c_str(), 1);
  Heightfield hf = test::randomHeightfield(40, 30, 8);
  const TerrainFrame f = TerrainFrame::from(squareDesc(400.0, 0.0, 100.0), hf);
  bool cached = true;
  const TerrainMasks first = loadOrBakeTerrainMasks(hf, f, &cached);
  EXPECT_FALSE(cached);
  const TerrainMasks second = loadOrBakeTerrainMasks(hf, f, &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(first.values, second.values);
  EXPECT_EQ(first.values, bakeTerrainMasks(hf, f).values);
  // Curvature is in metres per metre: another frame (taller heights) is another entry.
  const TerrainFrame taller = TerrainFrame::from(squareDesc(400.0, 0.0, 300.0), hf);
  const TerrainMasks third = loadOrBakeTerrainMasks(hf, taller, &cached);
  unsetenv("TERRAMARCH_CACHE_DIR");
  EXPECT_FALSE(cached);
  EXPECT_EQ(third.values, bakeTerrainMasks(hf, taller).values);
}

TEST(Masks, AValleyGathersTheFlowAndIsConcave) {
  // A V-shaped valley along z, its floor at x = 16, sloping down towards +z: D8 flow
  // gathers on the floor and grows downstream; the floor is concave, the flat flanks are
  // not curved at all.
  const int n = 33;
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x)
      hf.values[size_t(z) * n + x] = float(0.5 + 0.01 * std::abs(x - 16) - 0.004 * z);
  hf.rehash();
  const TerrainFrame f = TerrainFrame::from(squareDesc(320.0, 0.0, 100.0), hf);  // 10 m cells
  const TerrainMasks m = bakeTerrainMasks(hf, f);
  ASSERT_EQ(m.values.size(), size_t(n * n));
  auto at = [&](int x, int z) { return m.values[size_t(z) * n + x]; };
  for (int z = 4; z < n - 1; ++z) {
    EXPECT_GT(at(16, z).y, at(16, z - 3).y) << "flow must grow downstream at z " << z;
    // Curvature: the slope changes by 2 x 0.01 x 100 m / 10 m across the floor.
    EXPECT_NEAR(at(16, z).x, 0.2, 1e-4) << z;
    EXPECT_NEAR(at(8, z).x, 0.0, 1e-4) << z;
  }
  // The floor drains far more than the far flanks; the mask stays in [0, 1].
  EXPECT_GT(at(16, n - 2).y, at(3, n - 2).y + 0.2f);
  for (const glm::vec3& v : m.values) {
    EXPECT_GE(v.y, 0.0f);
    EXPECT_LE(v.y, 1.0f);
  }
}

TEST(Masks, OnATiltedPlaneEachSampleDrainsTheRowsAboveIt) {
  // Sloping down towards +z: every sample's steepest lower neighbour is the one straight
  // below (a diagonal drops as much over a longer run), so row z drains z + 1 samples,
  // and after the 5x5 widening it shows the row two below: min(z + 3, rows) samples.
  const int w = 9, rows = 40;
  Heightfield hf = makeFlatHeightfield(w, rows, 0.0f);
  for (int z = 0; z < rows; ++z)
    for (int x = 0; x < w; ++x) hf.values[size_t(z) * w + x] = 1.0f - float(z) / float(rows - 1);
  hf.rehash();
  const TerrainFrame f = TerrainFrame::from(squareDesc(90.0, 0.0, 50.0), hf);
  const TerrainMasks m = bakeTerrainMasks(hf, f);
  const double norm = 1.0 / std::log2(1.0 + double(w) * rows);
  for (int z = 0; z < rows; ++z)
    for (int x = 0; x < w; ++x)
      EXPECT_NEAR(m.values[size_t(z) * w + x].y, std::log2(1.0 + std::min(z + 3, rows)) * norm,
                  1e-6)
          << x << "," << z;
}

TEST(Masks, SkyVisibilityOnAPlaneIsItsKnownHorizonAndFlatGroundSeesAllTheSky) {
  // A plane rising along +x with slope a: from any sample 12 cells from the edges, the
  // directions towards +x see the horizon at sin = a cos(theta) / sqrt(1 + (a cos)^2),
  // the others nothing above level ground.
  const int n = 65;
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) hf.values[size_t(z) * n + x] = float(x) / float(n - 1);
  hf.rehash();
  const TerrainFrame f = TerrainFrame::from(squareDesc(640.0, 0.0, 320.0), hf);  // slope 0.5
  double expected = 1.0;
  for (int i = 0; i < 6; ++i) {
    const double c = std::cos(i * (std::numbers::pi / 3.0) + 0.3);
    if (c > 0.0) expected -= (0.5 * c / std::sqrt(1.0 + 0.25 * c * c)) / 6.0;
  }
  const TerrainMasks m = bakeTerrainMasks(hf, f);
  for (int z = 13; z < n - 13; z += 7)
    for (int x = 13; x < n - 13; x += 7)
      EXPECT_NEAR(m.values[size_t(z) * n + x].z, expected, 1e-5) << x << "," << z;
  const Heightfield flat = makeFlatHeightfield(17, 17, 0.3f);
  for (const glm::vec3& v :
       bakeTerrainMasks(flat, TerrainFrame::from(squareDesc(160.0, 0.0, 50.0), flat)).values)
    EXPECT_EQ(v.z, 1.0f);
}
