// Known answers on the GPU: a flat heightmap's hit distance equals the analytic
// ray-plane distance at every pixel, for every method; a camera looking up sees only
// sky.
#include <gtest/gtest.h>

#include <cmath>

#include "gl_fixture.h"
#include "render/accuracy.h"
#include "render/camera.h"
#include "test_util.h"

using namespace terra;

namespace {

Scene flatScene(MarchMethod m) {
  Scene s;
  s.camera.position = {13.0, 120.0, 40.0};
  s.camera.yawDeg = 30.0;
  s.camera.pitchDeg = -35.0;
  s.camera.fovYDeg = 60.0;
  s.terrain.sizeMetres = {2000.0, 1600.0};
  s.terrain.heightRangeMetres = {-50.0, 150.0};  // v = 0.3 -> 10 m
  s.render.width = 96;
  s.render.height = 64;
  s.render.spp = 1;
  s.render.method = m;
  s.fog.densityPerMetre = 0.0;
  return s;
}

}  // namespace

class FlatPlane : public ::testing::TestWithParam<MarchMethod> {};

TEST_P(FlatPlane, HitDistanceIsAnalyticAtEveryPixel) {
  Scene s = flatScene(GetParam());
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  const double planeY = -50.0 + 0.3f * 200.0;
  RenderOutput out = test::renderWith(s, asset);
  const CameraBasis cam = makeCamera(s.camera);
  int checked = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
      if (d.y >= 0.0) continue;
      double t = (planeY - cam.position.y) / d.y;
      glm::dvec3 p = cam.position + d * t;
      if (std::abs(p.x) > 999.0 || std::abs(p.z) > 799.0) continue;
      float gpuT = out.aux.at(x, y, 0);
      ASSERT_GE(gpuT, 0.0f) << "miss at " << x << "," << y;
      EXPECT_NEAR(gpuT, t, 1e-4 * t) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, s.render.width * s.render.height / 3);
  EXPECT_EQ(out.stats.nanPixels, 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, FlatPlane,
                         ::testing::Values(MarchMethod::Cone, MarchMethod::Pom,
                                           MarchMethod::Linear),
                         [](const auto& info) { return std::string(methodName(info.param)); });

TEST(Sky, CameraLookingUpSeesOnlySky) {
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.pitchDeg = 60.0;
  s.sun.direction = glm::normalize(glm::dvec3(0.0, -1.0, 0.3));  // below the horizon: no disc
  TerrainAsset asset = test::makeAsset(test::randomHeightfield(65, 65, 3), s.terrain);
  RenderOutput out = test::renderWith(s, asset);
  EXPECT_EQ(out.stats.terrainPixels, 0);
  EXPECT_EQ(out.stats.nanPixels, 0);
  // Sky radiance rises monotonically from horizon towards zenith colour; every pixel is
  // between the horizon and zenith colours channel-wise.
  for (int y = 0; y < out.radiance.height; ++y)
    for (int x = 0; x < out.radiance.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float v = out.radiance.at(x, y, c);
        float a = float(s.sky.horizon[c] * s.sky.intensity),
              b = float(s.sky.zenith[c] * s.sky.intensity);
        EXPECT_GE(v, std::min(a, b) - 1e-5f);
        EXPECT_LE(v, std::max(a, b) + 1e-5f);
      }
}

TEST(Render, AxisAlignedCamerasGiveNoNaN) {
  Scene s = flatScene(MarchMethod::Cone);
  TerrainAsset asset = test::makeAsset(test::randomHeightfield(65, 65, 4), s.terrain);
  for (double pitch : {-90.0, 0.0, 90.0})
    for (double yaw : {0.0, 90.0, 180.0}) {
      s.camera.pitchDeg = pitch;
      s.camera.yawDeg = yaw;
      s.camera.position = {0.0, pitch == 0.0 ? 30.0 : 120.0, 0.0};
      RenderOutput out = test::renderWith(s, asset);
      EXPECT_EQ(out.stats.nanPixels, 0) << pitch << " " << yaw;
    }
  // A camera below the surface: every ray starts under the terrain.
  s.camera.position = {0.0, -60.0, 0.0};
  s.camera.pitchDeg = 0.0;
  RenderOutput under = test::renderWith(s, asset);
  EXPECT_EQ(under.stats.nanPixels, 0);
}
