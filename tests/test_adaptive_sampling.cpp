// Adaptive sampling end to end (render.noise_threshold; render/adaptive.h): a threshold
// no pixel meets is the fixed-spp image bit for bit, a scene without noise stops every
// pixel at the minimum with the minimum's image, and on the alpine afternoon
// (scenes/tests/alpine_afternoon.json, the default scene until 2026-12-22) it takes fewer
// samples than its cap and, for the samples it takes, lands nearer the converged image
// than fixed sampling does.
#include <gtest/gtest.h>

#include <cmath>

#include "core/tonemap.h"
#include "gl_fixture.h"
#include "render/adaptive.h"
#include "test_util.h"

using namespace terra;

namespace {

// Mean squared error of the displayed images, in 8-bit steps squared.
double displayedMse(const Scene& scene, const Image& a, const Image& b) {
  const Image da = toDisplay(a, float(scene.render.exposure), scene.render.toneMap);
  const Image db = toDisplay(b, float(scene.render.exposure), scene.render.toneMap);
  double sum = 0.0;
  for (size_t i = 0; i < da.pixels.size(); ++i) {
    const double d = 255.0 * (da.pixels[i] - db.pixels[i]);
    sum += d * d;
  }
  return sum / double(da.pixels.size());
}

// The alpine afternoon at a small size, with its assets. (On today's default, the eroded
// range, at 160x90 nearly every pixel is an edge: the threshold below stops few of them,
// and adaptive sampling there is no better than fixed.)
LoadedScene alpineAfternoonAt(int width, int height) {
  Scene authored = loadScene(test::sourcePath("scenes/tests/alpine_afternoon.json"));
  authored.render.width = width;
  authored.render.height = height;
  return loadSceneAssets(authored);
}

RenderOutput renderAt(const LoadedScene& loaded, int spp, double threshold,
                      double aaContrast = 0.0) {
  Scene s = loaded.scene;
  s.render.spp = spp;
  s.render.noiseThreshold = threshold;
  s.render.aaContrast = aaContrast;
  return test::renderWithSky(s, loaded.terrain, loaded.sky);
}

// Flat grey ground from straight above, no shadows, AO, fog or textures: every sample of
// a pixel sees the same colour.
LoadedScene flatGreyScene() {
  return loadSceneAssets(parseScene(
      R"({"camera": {"position": [0, 100, 0], "look_at": [0, 0, -0.001], "fov": 40},
          "terrain": {"albedo": [0.5, 0.5, 0.5]}, "sun": {"shadows": false},
          "sky": {"type": "gradient"},
          "render": {"width": 64, "height": 40, "ao": false}})",
      "flat.json", test::sourcePath("scenes")));
}

}  // namespace

TEST(AdaptiveSampling, AThresholdNoPixelMeetsIsTheFixedImageBitForBit) {
  const LoadedScene loaded = alpineAfternoonAt(96, 54);
  const RenderOutput fixed = renderAt(loaded, 8, 0.0);
  const RenderOutput adaptive = renderAt(loaded, 8, 1e-9);
  EXPECT_EQ(adaptive.radiance.pixels, fixed.radiance.pixels);
  EXPECT_EQ(adaptive.stats.samplesTaken, 8L * 96 * 54);
  EXPECT_EQ(fixed.stats.samplesTaken, 8L * 96 * 54);
  const auto& defines = adaptive.stats.defines;
  EXPECT_NE(std::find(defines.begin(), defines.end(), "HAS_ADAPTIVE 1"), defines.end());
  EXPECT_EQ(std::find(fixed.stats.defines.begin(), fixed.stats.defines.end(), "HAS_ADAPTIVE 1"),
            fixed.stats.defines.end());
}

TEST(AdaptiveSampling, ASceneWithoutNoiseStopsEveryPixelAtTheMinimum) {
  const LoadedScene loaded = flatGreyScene();
  const int minimum = AdaptiveSampler::minimumSamples(64);
  const RenderOutput adaptive = renderAt(loaded, 64, 0.01);
  EXPECT_EQ(adaptive.stats.samplesPerPixelMax, minimum);
  EXPECT_EQ(adaptive.stats.samplesTaken, long(minimum) * 64 * 40);
  EXPECT_EQ(adaptive.radiance.pixels, renderAt(loaded, minimum, 0.0).radiance.pixels);
}

TEST(AdaptiveSampling, OnTheAlpineAfternoonItBeatsFixedSamplingForTheSamplesItTakes) {
  const LoadedScene loaded = alpineAfternoonAt(160, 90);
  const RenderOutput reference = renderAt(loaded, 256, 0.0);
  const RenderOutput adaptive = renderAt(loaded, 32, 0.02);
  const double mean = adaptive.stats.samplesPerPixelMean;
  EXPECT_EQ(adaptive.stats.samplesPerPixelMin, AdaptiveSampler::minimumSamples(32));
  EXPECT_EQ(adaptive.stats.samplesPerPixelMax, 32);
  EXPECT_LT(mean, 0.75 * 32);  // measured 16.2 at this size (small images are mostly edges)
  EXPECT_EQ(adaptive.stats.nanPixels, 0);
  // Fixed sampling with as many samples as adaptive took on average, rounded up.
  const RenderOutput fixed = renderAt(loaded, int(std::ceil(mean)), 0.0);
  const double adaptiveMse = displayedMse(loaded.scene, adaptive.radiance, reference.radiance);
  const double fixedMse = displayedMse(loaded.scene, fixed.radiance, reference.radiance);
  std::printf(
      "adaptive: %.2f samples per pixel, MSE %.3f; fixed %d spp: MSE %.3f (8-bit steps^2)\n", mean,
      adaptiveMse, int(std::ceil(mean)), fixedMse);
  EXPECT_LT(adaptiveMse, fixedMse);
}

// Edge-adaptive antialiasing (render.aa_contrast): where the first sample shows no edge,
// a pixel stops at one sample, which is then its image; on the course scene's fractals
// and silhouettes it matches fixed sampling's error against a converged reference with
// fewer samples.
TEST(EdgeAntialiasing, AFlatSceneTakesOneSampleAPixelAndIsThatImage) {
  const LoadedScene loaded = flatGreyScene();
  const RenderOutput adaptive = renderAt(loaded, 8, 0.0, 0.01);
  EXPECT_EQ(adaptive.stats.samplesPerPixelMax, 1);
  EXPECT_EQ(adaptive.stats.samplesTaken, 64L * 40);
  EXPECT_EQ(adaptive.radiance.pixels, renderAt(loaded, 1, 0.0).radiance.pixels);
}

TEST(EdgeAntialiasing, OnTheCourseSceneItMatchesFixedSamplingWithFewerSamples) {
  Scene authored = loadScene(test::sourcePath("scenes/showcase/classic.json"));
  authored.render.width = 192;
  authored.render.height = 108;
  const LoadedScene loaded = loadSceneAssets(authored);
  Scene s = loaded.scene;
  s.render.spp = 32;
  s.render.aaContrast = 0.0;
  s.render.firstSample = 1000;  // samples the images under test never take
  const RenderOutput reference = test::renderWithSky(s, loaded.terrain, loaded.sky);
  const RenderOutput fixed = renderAt(loaded, 4, 0.0, 0.0);
  const RenderOutput adaptive = renderAt(loaded, 4, 0.0, 0.01);
  const double fixedMse = displayedMse(loaded.scene, fixed.radiance, reference.radiance);
  const double adaptiveMse = displayedMse(loaded.scene, adaptive.radiance, reference.radiance);
  std::printf("edge AA: %.2f samples per pixel, MSE %.3f; fixed 4 spp: MSE %.3f (8-bit steps^2)\n",
              adaptive.stats.samplesPerPixelMean, adaptiveMse, fixedMse);
  EXPECT_EQ(adaptive.stats.samplesPerPixelMin, 1);
  EXPECT_EQ(adaptive.stats.samplesPerPixelMax, 4);
  EXPECT_LT(adaptive.stats.samplesPerPixelMean, 3.0);
  EXPECT_LT(adaptiveMse, 1.05 * fixedMse);
  EXPECT_EQ(adaptive.stats.nanPixels, 0);
}

// The terrain's textures and micro-relief are filtered by footprint: they are left out of
// what is judged, so grass seen at a slant is no edge, while the objects on it are.
TEST(EdgeAntialiasing, FilteredTerrainDetailIsNoEdge) {
  Scene authored = loadScene(test::sourcePath("scenes/showcase/primitives.json"));
  authored.render.width = 320;
  authored.render.height = 180;
  const LoadedScene loaded = loadSceneAssets(authored);
  const RenderOutput adaptive = renderAt(loaded, 4, 0.0, 0.01);
  std::printf("edge AA on textured ground: %.2f samples per pixel\n",
              adaptive.stats.samplesPerPixelMean);
  // Measured 3.2 at this size; judged on the image itself (the detail counting as
  // edges), 4.0.
  EXPECT_LT(adaptive.stats.samplesPerPixelMean, 3.5);
  EXPECT_EQ(adaptive.stats.samplesPerPixelMax, 4);
}

// render.first_sample: a render split into disjoint sample ranges (over machines, say)
// averages to the render of them all, and the ranges are different samples.
TEST(SampleRanges, TheMeanOfDisjointRangesIsTheWholeRender) {
  const LoadedScene loaded = alpineAfternoonAt(64, 36);
  Scene s = loaded.scene;
  s.render.spp = 8;
  s.render.aaContrast = 0.0;  // each range would judge edges on its own first sample
  const RenderOutput whole = test::renderWithSky(s, loaded.terrain, loaded.sky);
  s.render.spp = 4;
  const RenderOutput first = test::renderWithSky(s, loaded.terrain, loaded.sky);
  s.render.firstSample = 4;
  const RenderOutput second = test::renderWithSky(s, loaded.terrain, loaded.sky);
  ASSERT_EQ(whole.radiance.pixels.size(), first.radiance.pixels.size());
  double worst = 0.0;
  size_t differ = 0;
  for (size_t i = 0; i < whole.radiance.pixels.size(); ++i) {
    const double mean = 0.5 * (double(first.radiance.pixels[i]) + second.radiance.pixels[i]);
    worst = std::max(worst, std::abs(mean - whole.radiance.pixels[i]) /
                                std::max(1e-3, double(whole.radiance.pixels[i])));
    if (first.radiance.pixels[i] != second.radiance.pixels[i]) ++differ;
  }
  EXPECT_LT(worst, 1e-5);  // float sums in another order
  // Other jitters and random numbers: most pixels (an edge, a texture, a penumbra) differ.
  EXPECT_GT(differ, whole.radiance.pixels.size() / 4);
}
