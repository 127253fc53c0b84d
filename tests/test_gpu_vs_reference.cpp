// The shader against the exact CPU reference on random cameras over generated
// heightmaps: the exact methods (cone, maxmip) have no holes and no false hits, and
// their depth error is a small fraction of a texel.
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
  MarchMethod method;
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
  s.sky.type = SkyType::Gradient;
  s.sky.resolution = 16;
  return s;
}

// Renders `views` random views of the map with an exact method and expects each to
// match the exact reference: no holes, no false hits, depth within 0.05 texel, no ray
// out of budget, no NaN. Returns the number of reference hits seen.
long expectExactOnRandomViews(const Heightfield& hf, const TerrainDesc& terrain, uint32_t seed,
                              int views, MarchMethod method) {
  TerrainAsset asset = test::makeAsset(hf, terrain);
  std::mt19937 rng(seed);
  long hits = 0;
  for (int view = 0; view < views; ++view) {
    Scene s = randomView(rng, terrain, method);
    RenderOutput out = test::renderWith(s, asset);
    AccuracyReport r = measureAccuracy(s, hf, asset.frame, out.aux);
    EXPECT_EQ(r.holes, 0) << "view " << view;
    EXPECT_EQ(r.falseHits, 0) << "view " << view;
    EXPECT_LE(r.depthErrorMaxTexels, 0.05) << "view " << view;
    EXPECT_EQ(out.stats.budgetExhausted, 0) << "view " << view;
    EXPECT_EQ(out.stats.nanPixels, 0) << "view " << view;
    hits += r.referenceHits;
  }
  return hits;
}

}  // namespace

class ExactVsReference : public ::testing::TestWithParam<Case> {};

TEST_P(ExactVsReference, NoHolesNoFalseHitsSubTexelDepth) {
  const Case c = GetParam();
  Heightfield hf = test::randomHeightfield(c.w, c.h, c.seed, 6);
  TerrainDesc terrain;
  terrain.sizeMetres = {double(c.w - 1) * 4.0, double(c.h - 1) * 4.0};
  terrain.heightRangeMetres = {0.0, 300.0};
  EXPECT_GT(expectExactOnRandomViews(hf, terrain, c.seed * 7 + 1, 6, c.method), 1000);
}

INSTANTIATE_TEST_SUITE_P(
    Heightmaps, ExactVsReference,
    ::testing::Values(Case{1, 129, 129, MarchMethod::Cone}, Case{2, 200, 77, MarchMethod::Cone},
                      Case{3, 257, 257, MarchMethod::Cone}, Case{1, 129, 129, MarchMethod::MaxMip},
                      Case{2, 200, 77, MarchMethod::MaxMip},
                      Case{3, 257, 257, MarchMethod::MaxMip}),
    [](const auto& info) {
      return std::string(methodName(info.param.method)) + "_seed" + std::to_string(info.param.seed);
    });

// Heightmaps built to break marchers: white noise at the sample rate, isolated
// one-sample needles, vertical walls (unit steps between neighbours) and a checkerboard.
enum class Adversary { WhiteNoise, Needles, Walls, Checker };

Heightfield adversarialHeightfield(Adversary a, int n) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      float& v = hf.values[size_t(z) * n + x];
      switch (a) {
        case Adversary::WhiteNoise:
          v = u(rng);
          break;
        case Adversary::Needles:
          v = (u(rng) < 0.01f) ? 1.0f : 0.05f * u(rng);
          break;
        case Adversary::Walls:
          v = float((x / 9 + z / 13) % 3) * 0.4f;
          break;
        case Adversary::Checker:
          v = ((x + z) & 1) ? 1.0f : 0.0f;
          break;
      }
    }
  hf.rehash();
  return hf;
}

std::string adversaryName(Adversary a) {
  switch (a) {
    case Adversary::WhiteNoise:
      return "white_noise";
    case Adversary::Needles:
      return "needles";
    case Adversary::Walls:
      return "walls";
    case Adversary::Checker:
      return "checker";
  }
  return "unknown";
}

class ExactVsReferenceAdversarial
    : public ::testing::TestWithParam<std::tuple<Adversary, MarchMethod>> {};

TEST_P(ExactVsReferenceAdversarial, NoHolesNoFalseHits) {
  const auto [adversary, method] = GetParam();
  Heightfield hf = adversarialHeightfield(adversary, 97);
  TerrainDesc terrain;
  terrain.sizeMetres = {384.0, 384.0};
  terrain.heightRangeMetres = {0.0, 60.0};
  const long hits = expectExactOnRandomViews(hf, terrain, 77 + uint32_t(adversary), 4, method);
  std::printf("%s: %ld reference hits over 4 views\n", adversaryName(adversary).c_str(), hits);
  EXPECT_GT(hits, 2000);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, ExactVsReferenceAdversarial,
    ::testing::Combine(::testing::Values(Adversary::WhiteNoise, Adversary::Needles,
                                         Adversary::Walls, Adversary::Checker),
                       ::testing::Values(MarchMethod::Cone, MarchMethod::MaxMip)),
    [](const auto& info) {
      return adversaryName(std::get<0>(info.param)) + "_" + methodName(std::get<1>(info.param));
    });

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
