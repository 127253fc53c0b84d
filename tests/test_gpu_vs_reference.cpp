// The shader against the exact CPU reference on random cameras over generated
// heightmaps: the default method has no holes and no false hits, and its depth error
// is a small fraction of a texel.
#include <gtest/gtest.h>

#include <random>

#include "gl_fixture.h"
#include "render/accuracy.h"
#include "test_util.h"

using namespace terra;

namespace {

struct Case {
  uint32_t seed;
  int w, h;
};

Scene randomView(std::mt19937& rng, const TerrainDesc& terrain, MarchMethod m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  s.terrain = terrain;
  s.camera.position = {(u(rng) - 0.5) * terrain.sizeMetres.x * 1.2,
                       terrain.heightRangeMetres.y * (0.4 + u(rng)),
                       (u(rng) - 0.5) * terrain.sizeMetres.y * 1.2};
  s.camera.yawDeg = u(rng) * 360.0;
  s.camera.pitchDeg = -5.0 - u(rng) * 50.0;
  s.camera.fovYDeg = 40.0 + u(rng) * 40.0;
  s.render.width = 80;
  s.render.height = 60;
  s.render.spp = 1;
  s.render.method = m;
  s.sun.shadows = false;
  s.fog.densityPerMetre = 0.0;
  return s;
}

}  // namespace

class ConeVsReference : public ::testing::TestWithParam<Case> {};

TEST_P(ConeVsReference, NoHolesNoFalseHitsSubTexelDepth) {
  const Case c = GetParam();
  Heightfield hf = test::randomHeightfield(c.w, c.h, c.seed, 6);
  TerrainDesc terrain;
  terrain.sizeMetres = {double(c.w - 1) * 4.0, double(c.h - 1) * 4.0};
  terrain.heightRangeMetres = {0.0, 300.0};
  TerrainAsset asset = test::makeAsset(hf, terrain);
  std::mt19937 rng(c.seed * 7 + 1);
  long hits = 0;
  for (int view = 0; view < 6; ++view) {
    Scene s = randomView(rng, terrain, MarchMethod::Cone);
    RenderOutput out = test::renderWith(s, asset);
    AccuracyReport r = measureAccuracy(s, hf, asset.frame, out.aux);
    EXPECT_EQ(r.holes, 0) << "view " << view;
    EXPECT_EQ(r.falseHits, 0) << "view " << view;
    EXPECT_LE(r.depthErrorMaxTexels, 0.05) << "view " << view;
    EXPECT_EQ(out.stats.budgetExhausted, 0);
    EXPECT_EQ(out.stats.nanPixels, 0);
    hits += r.referenceHits;
  }
  EXPECT_GT(hits, 1000);
}

INSTANTIATE_TEST_SUITE_P(Heightmaps, ConeVsReference,
                         ::testing::Values(Case{1, 129, 129}, Case{2, 200, 77}, Case{3, 257, 257}),
                         [](const auto& info) { return "seed" + std::to_string(info.param.seed); });

TEST(LinearVsReference, FineFixedStepsFindTheSameSurface) {
  // The baseline with a generous budget agrees with the reference except at grazing
  // silhouettes, where a fixed step can jump over thin ridges.
  Heightfield hf = test::randomHeightfield(129, 129, 9, 5);
  TerrainDesc terrain;
  terrain.sizeMetres = {512.0, 512.0};
  terrain.heightRangeMetres = {0.0, 120.0};
  TerrainAsset asset = test::makeAsset(hf, terrain);
  std::mt19937 rng(99);
  Scene s = randomView(rng, terrain, MarchMethod::Linear);
  s.render.steps = 2048;
  RenderOutput out = test::renderWith(s, asset);
  AccuracyReport r = measureAccuracy(s, hf, asset.frame, out.aux);
  EXPECT_LE(double(r.holes), 0.01 * double(r.referenceHits));
  EXPECT_EQ(r.falseHits, 0);
}
