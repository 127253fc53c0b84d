// The sun's shadow height map (terrain/sun_shadow.h): known answers (a flat map is lit,
// a wall's shadow is the plane its top casts, an overhead sun lights all and a sun
// straight below none), then its visibility against the exact CPU shadow ray at random
// points on and above rough terrain, for suns from every side and height.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "terrain/reference.h"
#include "terrain/sun_shadow.h"
#include "test_util.h"

using namespace terra;

namespace {

TerrainFrame frameOf(const Heightfield& hf, double sizeMetres, double lo, double hi) {
  TerrainDesc d;
  d.sizeMetres = {sizeMetres, sizeMetres};
  d.heightRangeMetres = {lo, hi};
  return TerrainFrame::from(d, hf);
}

glm::dvec3 sunAt(double azimuthDeg, double elevationDeg) {
  const double a = glm::radians(azimuthDeg), e = glm::radians(elevationDeg);
  return {std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)};
}

}  // namespace

TEST(SunShadow, AFlatMapIsLitEverywhereFromAnySun) {
  const Heightfield hf = makeFlatHeightfield(33, 17, 0.5f);
  const TerrainFrame frame = frameOf(hf, 320.0, 0.0, 100.0);
  for (double elevation : {2.0, 30.0, 89.0})
    for (double azimuth : {0.0, 37.0, 135.0, 260.0}) {
      const SunShadowMap map = bakeSunShadowMap(hf, frame, sunAt(azimuth, elevation));
      for (float l : map.values) ASSERT_FLOAT_EQ(l, 0.5f) << azimuth << " " << elevation;
    }
}

TEST(SunShadow, AWallsShadowIsThePlaneItsTopCasts) {
  // 101 x 101 samples 1 m apart over heights 0 ... 100 m: a wall 40 m high along x >= 80.
  // A sun in the +x direction at elevation e: in front of the wall, L = 40 - (80 - x) tan e
  // where that is above the ground, whatever the sun's azimuth within the wall's reach.
  Heightfield hf = makeFlatHeightfield(101, 101, 0.0f);
  for (int z = 0; z < 101; ++z)
    for (int x = 80; x < 101; ++x) hf.values[size_t(z) * 101 + x] = 0.4f;
  hf.rehash();
  const TerrainFrame frame = frameOf(hf, 100.0, 0.0, 100.0);
  for (double elevation : {20.0, 45.0}) {
    const double tanE = std::tan(glm::radians(elevation));
    for (double azimuth : {0.0, 25.0, -25.0}) {
      const SunShadowMap map = bakeSunShadowMap(hf, frame, sunAt(azimuth, elevation));
      // The sun's horizontal distance to the wall's face from x is (80 - x) / cos(azimuth);
      // from rows 40 ... 60 the line meets the face within the map.
      const double perMetre = tanE / std::cos(glm::radians(azimuth));
      for (int z = 40; z <= 60; ++z)
        for (int x = 0; x < 80; ++x) {
          const double expected = std::max(0.0, 40.0 - (80 - x) * perMetre);
          const double got = frame.worldHeight(map.values[size_t(z) * 101 + x]);
          ASSERT_NEAR(got, expected, 1e-3)
              << "x " << x << " z " << z << " azimuth " << azimuth << " elevation " << elevation;
        }
    }
  }
}

TEST(SunShadow, AnOverheadSunLightsAllAndASunBelowLightsNothing) {
  const Heightfield hf = test::randomHeightfield(33, 33, 3);
  const TerrainFrame frame = frameOf(hf, 320.0, 0.0, 100.0);
  const SunShadowMap up = bakeSunShadowMap(hf, frame, {0.0, 1.0, 0.0});
  EXPECT_EQ(up.values, hf.values);
  const SunShadowMap down = bakeSunShadowMap(hf, frame, {0.0, -1.0, 0.0});
  for (float l : down.values) ASSERT_GT(l, 1e38f);
  // A sun a little below the horizon: every sample but those on the sun's side edge is
  // shadowed at its own height, and L never falls below the surface.
  const SunShadowMap low = bakeSunShadowMap(hf, frame, sunAt(10.0, -1.0));
  for (size_t i = 0; i < hf.values.size(); ++i) ASSERT_GE(low.values[i], hf.values[i]);
}

// Points on the surface and above it (up to the map's top), each lit or not by the map,
// against the exact reference shadow ray from the same point. On rough noise the map's
// interpolation between samples misjudges only points whose ray grazes the terrain
// within a fraction of a sample.
TEST(SunShadow, VisibilityMatchesTheExactShadowRayOnRoughTerrain) {
  const Heightfield hf = test::randomHeightfield(257, 257, 11, 6);
  const TerrainFrame frame = frameOf(hf, 2560.0, 0.0, 400.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tried = 0, differ = 0, differOnSurface = 0, shadowed = 0;
  double bakeMsWorst = 0.0;
  for (double elevation : {4.0, 12.0, 35.0})
    for (double azimuth : {0.0, 31.0, 90.0, 155.0, 230.0, 301.0}) {
      const glm::dvec3 toSun = sunAt(azimuth, elevation);
      const auto t0 = std::chrono::steady_clock::now();
      const SunShadowMap map = bakeSunShadowMap(hf, frame, toSun);
      bakeMsWorst = std::max(
          bakeMsWorst,
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      for (int i = 0; i < 400; ++i) {
        const double x = frame.boxMin.x + u(rng) * (frame.boxMax.x - frame.boxMin.x);
        const double z = frame.boxMin.z + u(rng) * (frame.boxMax.z - frame.boxMin.z);
        const double ground = surfaceHeight(hf, frame, x, z);
        // Half on the surface (0.02 m above it, as the shader's bias), half above it.
        const double y = (i % 2 == 0 ? ground : ground + u(rng) * (frame.boxMax.y - ground)) + 0.02;
        const glm::dvec3 p{x, y, z};
        const bool byRay = !intersectTerrainReference(hf, frame, p, toSun).hit;
        // As the shader does (lighting/shadows.glsl): the first two cells exactly, then
        // the map where the ray has got to.
        const double tSplit = 2.0 * frame.cellMetres.x / std::hypot(toSun.x, toSun.z);
        const glm::dvec3 q = p + toSun * tSplit;
        const bool inside = q.x >= frame.boxMin.x && q.x <= frame.boxMax.x &&
                            q.z >= frame.boxMin.z && q.z <= frame.boxMax.z;
        const bool byMap = !intersectTerrainReference(hf, frame, p, toSun, 0.0, tSplit).hit &&
                           (inside ? q.y >= sunShadowHeight(map, frame, q.x, q.z)
                                   : !intersectTerrainReference(hf, frame, q, toSun).hit);
        ++tried;
        differ += byMap != byRay;
        differOnSurface += byMap != byRay && i % 2 == 0;
        shadowed += !byRay;
      }
    }
  const double fraction = double(differ) / tried;
  std::printf(
      "sun shadow map: %d of %d points differ from the exact ray (%.2f%%; %d of them on "
      "the surface), %d shadowed; bake of 257^2 at most %.2f ms\n",
      differ, tried, 100.0 * fraction, differOnSurface, shadowed, bakeMsWorst);
  EXPECT_GT(shadowed, tried / 20);  // the comparison must see shadows at all
  EXPECT_LT(fraction, 0.005);
}
