// Checks that render with a debug switch. render.debug_nan: no showcase has a non-finite
// sample. render.object_bounds: invariants of the objects' accelerations: every one of them (the
// scene box, the group boxes, the cheap distance bounds below a limit, the skipped subtrahends, the
// soft shadow's and AO's culls) only saves work. Rendered with render.object_bounds = false, which
// compiles them all out (NO_OBJECT_BOUNDS), an image must not change beyond the sphere tracer's own
// tolerance: on every showcase, the hero, and randomly placed objects. The classic showcase's red
// sphere is the regression case of a penumbra estimate fed a distance bound, which cut its shadow
// into sharp fragments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "core/tonemap.h"
#include "gl_fixture.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

// Differences that matter are regions (a shadow cut into fragments, a darkened
// penumbra), not pixels: a silhouette or a fractal's detail may flip a pixel between
// hit and miss as the tracer's steps fall elsewhere. So the images are compared as
// means over 4x4 blocks.
struct ImageDifference {
  double meanAbs = 0.0;       // 8-bit steps, over all channels of all pixels
  double fractionOver = 0.0;  // 4x4 blocks whose mean differs by more than 8 steps in a channel
};

ImageDifference displayDifference(const Scene& scene, const Image& a, const Image& b) {
  const Image da = toDisplay(a, float(scene.render.exposure), scene.render.toneMap);
  const Image db = toDisplay(b, float(scene.render.exposure), scene.render.toneMap);
  EXPECT_EQ(da.width, db.width);
  ImageDifference d;
  for (size_t i = 0; i < da.pixels.size(); ++i)
    d.meanAbs += 255.0 * std::abs(da.pixels[i] - db.pixels[i]);
  d.meanAbs /= double(da.pixels.size());
  constexpr int kBlock = 4;
  size_t blocks = 0, over = 0;
  for (int by = 0; by + kBlock <= da.height; by += kBlock)
    for (int bx = 0; bx + kBlock <= da.width; bx += kBlock) {
      float worst = 0.0f;
      for (int c = 0; c < 3; ++c) {
        float sum = 0.0f;
        for (int y = by; y < by + kBlock; ++y)
          for (int x = bx; x < bx + kBlock; ++x) sum += da.at(x, y, c) - db.at(x, y, c);
        worst = std::max(worst, 255.0f * std::abs(sum) / float(kBlock * kBlock));
      }
      ++blocks;
      if (worst > 8.0f) ++over;
    }
  d.fractionOver = double(over) / double(blocks);
  return d;
}

// Renders the scene with and without the bounds and compares the two.
void expectBoundsChangeNothing(Scene authored, const std::string& label) {
  authored.render.width = 200;
  authored.render.height = 112;
  authored.render.spp = 4;
  authored.render.objectBounds = true;
  const LoadedScene loaded = loadSceneAssets(authored);
  Scene unbounded = loaded.scene;
  unbounded.render.objectBounds = false;
  const RenderOutput bounded = test::renderWithSky(loaded.scene, loaded.terrain, loaded.sky);
  const RenderOutput exact = test::renderWithSky(unbounded, loaded.terrain, loaded.sky);
  EXPECT_EQ(bounded.stats.nanPixels, 0) << label;
  EXPECT_EQ(exact.stats.nanPixels, 0) << label;
  const ImageDifference d = displayDifference(loaded.scene, bounded.radiance, exact.radiance);
  std::printf("%s: mean |difference| %.3f/255, %.2f%% of 4x4 blocks over 8/255\n", label.c_str(),
              d.meanAbs, 100.0 * d.fractionOver);
  // Measured: at most 0.76/255 and 1.3% of blocks (the CSG showcase's thin subtracted
  // frames, the fractals' detail).
  EXPECT_LE(d.meanAbs, 1.0) << label;
  EXPECT_LE(d.fractionOver, 0.02) << label;
}

std::vector<std::string> showcaseScenes() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(test::sourcePath("scenes/showcase")))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  names.push_back("hero");
  return names;
}

}  // namespace

class ObjectBounds : public ::testing::TestWithParam<std::string> {};

TEST_P(ObjectBounds, ChangeNothingInTheImage) {
  const std::string name = GetParam();
  const std::string path = name == "hero" ? test::sourcePath("scenes/hero.json")
                                          : test::sourcePath("scenes/showcase/" + name + ".json");
  expectBoundsChangeNothing(loadScene(path), name);
}

INSTANTIATE_TEST_SUITE_P(Showcases, ObjectBounds, ::testing::ValuesIn(showcaseScenes()));

// Random primitives and CSG groups on flat ground, each seed its own arrangement: the
// bounds must hold for shapes and operators nobody chose by hand.
TEST(ObjectBounds, ChangeNothingForRandomlyPlacedObjects) {
  const char* types[] = {"sphere",  "box",      "round_box", "torus",
                         "capsule", "cylinder", "cone",      "hex_prism"};
  const char* ops[] = {"union",        "subtract",        "intersect",
                       "smooth_union", "smooth_subtract", "smooth_intersect"};
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::ostringstream objects;
    for (int i = 0; i < 7; ++i) {
      const bool opensGroup = i == 0 || u(rng) < 0.5;
      if (i) objects << ",\n";
      objects << "{\"type\": \"" << types[int(u(rng) * 8) % 8] << "\", \"radius\": " << 0.3 + u(rng)
              << ", \"height\": " << 0.5 + 1.5 * u(rng) << ", \"tube\": 0.25, \"top_radius\": 0.2"
              << ", \"size\": [" << 0.5 + u(rng) << ", " << 0.5 + u(rng) << ", " << 0.5 + u(rng)
              << "]"
              << ", \"rounding\": 0.1, \"rotation\": [" << 90 * u(rng) << ", " << 90 * u(rng)
              << ", 0]"
              << ", \"position\": [" << -3 + 6 * u(rng) << ", " << 0.2 + 1.5 * u(rng) << ", "
              << -3 + 4 * u(rng) << "], \"material\": \"" << (u(rng) < 0.3 ? "steel" : "clay")
              << "\"";
      if (!opensGroup)
        objects << ", \"op\": \"" << ops[1 + int(u(rng) * 5) % 5] << "\", \"blend\": 0.3";
      objects << "}";
    }
    const std::string text = std::string(R"({
      "camera": {"position": [0, 3, 7], "look_at": [0, 0.5, 0], "fov": 55},
      "sun": {"direction": [0.5, 0.7, 0.4], "shadow_softness": 2},
      "terrain": {"albedo": [0.5, 0.5, 0.5]},
      "materials": [{"name": "clay", "type": "diffuse", "albedo": [0.7, 0.3, 0.2]},
                    {"name": "steel", "type": "metal", "albedo": [0.9, 0.9, 0.9], "roughness": 0.2}],
      "objects": [)") + objects.str() +
                             "]}";
    expectBoundsChangeNothing(parseScene(text, "random objects", test::sourcePath("scenes")),
                              "seed " + std::to_string(seed));
  }
}

// render.debug_nan paints every non-finite sample magenta before it is averaged, so a
// NaN that one sample of many produces is not diluted away: no showcase may show one.
TEST_P(ObjectBounds, NoSampleOfAnyShowcaseIsNonFinite) {
  const std::string name = GetParam();
  const std::string path = name == "hero" ? test::sourcePath("scenes/hero.json")
                                          : test::sourcePath("scenes/showcase/" + name + ".json");
  Scene authored = loadScene(path);
  authored.render.width = 160;
  authored.render.height = 90;
  authored.render.spp = 4;
  authored.render.debugNan = true;
  const LoadedScene loaded = loadSceneAssets(authored);
  const RenderOutput out = test::renderWithSky(loaded.scene, loaded.terrain, loaded.sky);
  EXPECT_EQ(out.stats.nanPixels, 0);
  int magenta = 0;
  for (int y = 0; y < out.radiance.height; ++y)
    for (int x = 0; x < out.radiance.width; ++x)
      if (out.radiance.at(x, y, 0) > 1e3f && out.radiance.at(x, y, 2) > 1e3f &&
          out.radiance.at(x, y, 1) < 1e3f)
        ++magenta;
  EXPECT_EQ(magenta, 0) << name;
}

TEST(Specialization, TheUberProgramDrawsWhatTheSpecializedOneDraws) {
  // Every feature compiled in and each switched by the Frame block's mask
  // (render/features.h kDebugUberShader): the same image within 1/255, on scenes that
  // use the terrain's features (the default), objects (the classic showcase) and water,
  // clouds, fog and the atmosphere (the alpine gallery scene). The uber program holds
  // every SDF shape and repetition, a specialized one only the scene's (HAS_SDF_*): the
  // primitives and fractals showcases use all eleven shapes between them, the repetition
  // showcase repeats.
  for (const char* path : {"scenes/default.json", "scenes/showcase/classic.json",
                           "scenes/gallery/alpine.json", "scenes/showcase/primitives.json",
                           "scenes/showcase/fractals.json", "scenes/showcase/repetition.json"}) {
    Scene authored = loadScene(test::sourcePath(path), {"render.width=96", "render.height=54",
                                                        "render.spp=1", "sky.resolution=64"});
    const LoadedScene loaded = loadSceneAssets(authored);
    Scene uber = loaded.scene;
    uber.render.uberShader = true;
    const RenderOutput specialized = test::renderWithSky(loaded.scene, loaded.terrain, loaded.sky);
    const RenderOutput switched = test::renderWithSky(uber, loaded.terrain, loaded.sky);
    const Image a =
        toDisplay(specialized.radiance, float(uber.render.exposure), uber.render.toneMap);
    const Image b = toDisplay(switched.radiance, float(uber.render.exposure), uber.render.toneMap);
    float worst = 0.0f;
    for (size_t i = 0; i < a.pixels.size(); ++i)
      worst = std::max(worst, std::abs(a.pixels[i] - b.pixels[i]));
    EXPECT_LE(255.0f * worst, 1.0f) << path;
    EXPECT_EQ(switched.stats.nanPixels, 0) << path;
  }
}
