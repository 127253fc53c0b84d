// The exact terrain methods under stress, against the exact CPU reference at default
// settings: flat and constant maps seen from 100 m to 100 km (float's resolution of
// camera-relative heights there is a millimetre or more, as much as the box's pad),
// 9000 m walls on a 1 m grid, white noise, one-sample needles beside the camera, 1xN
// strips, the map's outer edges and grazing cameras. Every case must give 0 holes, 0
// false hits, 0 rays out of budget and sub-texel depth; and a shadow ray that runs out
// of budget must not let light through.
#include <gtest/gtest.h>

#include <random>

#include "gl_fixture.h"
#include "core/ids.h"
#include "render/accuracy.h"
#include "test_util.h"

using namespace terra;

namespace {

const MarchMethod kExact[] = {MarchMethod::Cone, MarchMethod::MaxMip};

Scene viewOf(const TerrainDesc& terrain, glm::dvec3 eye, glm::dvec3 target, MarchMethod m) {
  Scene s;
  s.terrain = terrain;
  s.camera.position = eye;
  s.camera.hasLookAt = true;
  s.camera.lookAt = target;
  s.camera.fovYDeg = 50.0;
  s.render.width = 160;
  s.render.height = 90;
  s.render.spp = 1;
  s.render.method = m;
  s.sun.shadows = false;
  s.sky.type = SkyType::Gradient;
  s.sky.resolution = 16;
  return s;
}

// Expects the view to be exact; returns its reference hits.
long expectExact(const Heightfield& hf, const TerrainAsset& asset, const Scene& s,
                 const std::string& label) {
  RenderOutput out = test::renderWith(s, asset);
  AccuracyReport r = measureAccuracy(s, hf, asset.frame, out.aux);
  const std::string where = label + " (" + methodName(s.render.method) + ")";
  EXPECT_EQ(r.holes, 0) << where;
  EXPECT_EQ(r.falseHits, 0) << where;
  EXPECT_LE(r.depthErrorMaxTexels, 0.05) << where;
  EXPECT_EQ(out.stats.budgetExhausted, 0) << where << ", steps_max " << out.stats.stepsMax;
  EXPECT_EQ(out.stats.nanPixels, 0) << where;
  return r.referenceHits;
}

Heightfield mapOf(int w, int h, const std::function<float(int, int)>& f) {
  Heightfield hf = makeFlatHeightfield(w, h, 0.0f);
  for (int z = 0; z < h; ++z)
    for (int x = 0; x < w; ++x) hf.values[size_t(z) * w + x] = f(x, z);
  hf.rehash();
  return hf;
}

// Rough value noise (test::randomHeightfield) placed on a square of sizeMetres with
// reliefMetres of height, its accelerations built.
struct RoughMap {
  Heightfield hf;
  TerrainDesc terrain;
  TerrainAsset asset;
};
RoughMap roughMap(int samples, uint32_t seed, int octaves, double sizeMetres, double reliefMetres) {
  RoughMap r;
  r.hf = test::randomHeightfield(samples, samples, seed, octaves);
  r.terrain.sizeMetres = {sizeMetres, sizeMetres};
  r.terrain.heightRangeMetres = {0.0, reliefMetres};
  r.asset = test::makeAsset(r.hf, r.terrain);
  return r;
}

}  // namespace

TEST(MarchStress, FlatAndConstantMapsAreWholeFromAnyAltitude) {
  // The default flat plane (2x2) and a constant 65x65 map, 4 km wide, from 100 m, 10 km
  // and 100 km, straight down and oblique. A 1e6 m map from 5e5 m as well.
  struct Map {
    std::string name;
    Heightfield hf;
    double size;
  };
  const std::vector<Map> maps = {{"flat", makeFlatHeightfield(2, 2, 0.0f), 4000.0},
                                 {"constant", makeFlatHeightfield(65, 65, 0.5f), 4000.0},
                                 {"huge constant", makeFlatHeightfield(65, 65, 0.5f), 1e6}};
  for (const Map& map : maps) {
    TerrainDesc terrain;
    terrain.sizeMetres = {map.size, map.size};
    terrain.heightRangeMetres = {0.0, 600.0};
    TerrainAsset asset = test::makeAsset(map.hf, terrain);
    const std::vector<double> altitudes =
        map.size > 1e5 ? std::vector<double>{5e5} : std::vector<double>{100.0, 1e4, 1e5};
    for (double alt : altitudes)
      for (MarchMethod m : kExact) {
        const std::string at = map.name + " from " + std::to_string(int(alt)) + " m";
        // As narrow a view as makes the map fill most of the frame: a telephoto shot.
        const double ground = asset.frame.worldHeight(map.hf.values[0]);  // altitude above it
        Scene down = viewOf(terrain, {0.0, ground + alt, 1e-3 * alt}, {0.0, ground, 0.0}, m);
        down.camera.fovYDeg = std::min(50.0, glm::degrees(2.0 * std::atan(0.4 * map.size / alt)));
        EXPECT_GT(expectExact(map.hf, asset, down, at + " straight down"), 5000) << at;
        // Oblique: the nearer half of the map under a 40-degree view.
        expectExact(map.hf, asset,
                    viewOf(terrain, {-0.3 * map.size, ground + alt, -0.3 * map.size},
                           {0.0, ground, 0.0}, m),
                    at + " oblique");
      }
  }
}

TEST(MarchStress, SheerWallsNoiseStripsAndEdgesFinishWithinTheDefaultBudget) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> blocks(64);
  for (float& b : blocks) b = u(rng) < 0.5f ? 1.0f : 0.0f;
  // 9000 m walls on a 1 m grid, in blocks 48 cells wide.
  const Heightfield walls = mapOf(
      385, 385, [&](int x, int z) { return blocks[size_t((x / 48) % 8 + 8 * ((z / 48) % 8))]; });
  const Heightfield noise = mapOf(257, 257, [&](int, int) { return u(rng); });
  const Heightfield strip = mapOf(2, 513, [&](int, int z) { return float((z / 7) % 2); });
  struct Case {
    std::string name;
    const Heightfield* hf;
    double cell, range;
    glm::dvec3 eye, target;
  };
  const double wallTop = 9000.0;
  const std::vector<Case> cases = {
      {"walls from above", &walls, 1.0, wallTop, {20.0, 12000.0, 30.0}, {0.0, 0.0, 0.0}},
      {"walls, oblique", &walls, 1.0, wallTop, {-250.0, 9100.0, -250.0}, {0.0, 4000.0, 0.0}},
      {"walls, grazing their tops",
       &walls,
       1.0,
       wallTop,
       {-250.0, wallTop + 0.5, -230.0},
       {200.0, wallTop + 0.5, 200.0}},
      {"walls, from a wall's foot", &walls, 1.0, wallTop, {3.0, 1.0, 3.0}, {100.0, 3000.0, 60.0}},
      {"noise, grazing", &noise, 1.0, 300.0, {-140.0, 200.0, -140.0}, {0.0, 150.0, 0.0}},
      {"noise, pitch 0", &noise, 1.0, 300.0, {-140.0, 150.0, -130.0}, {100.0, 150.0, 100.0}},
      {"noise, pitch -0.01 deg",
       &noise,
       1.0,
       300.0,
       {-140.0, 150.0, -130.0},
       {100.0, 150.0 - 245.0 * std::tan(glm::radians(0.01)), 100.0}},
      {"1xN strip", &strip, 1.0, 50.0, {-30.0, 60.0, -300.0}, {0.0, 0.0, 0.0}},
      {"map edge from outside", &noise, 1.0, 300.0, {0.0, 160.0, -400.0}, {0.0, 150.0, 0.0}},
  };
  for (const Case& c : cases) {
    TerrainDesc terrain;
    terrain.sizeMetres = {c.cell * c.hf->cellsX(), c.cell * c.hf->cellsZ()};
    terrain.heightRangeMetres = {0.0, c.range};
    TerrainAsset asset = test::makeAsset(*c.hf, terrain);
    for (MarchMethod m : kExact)
      expectExact(*c.hf, asset, viewOf(terrain, c.eye, c.target, m), c.name);
  }
}

TEST(MarchStress, ConeHandsACrawlingRayToTheHierarchy) {
  // Beside 9000 m walls (blocks 300 cells wide) the cones are flat and a cone step
  // crosses one cell: looking along a wall's foot, a ray crawls hundreds of them. Held to
  // kConeStepsBeforeHierarchy cone steps, such rays run out; by default they go on through the
  // max-mip pyramid and finish in about as many more steps as the pyramid alone would take.
  const Heightfield walls =
      mapOf(1025, 1025, [](int x, int z) { return ((x / 300) + (z / 300)) % 2 ? 1.0f : 0.0f; });
  TerrainDesc terrain;
  terrain.sizeMetres = {1024.0, 1024.0};
  terrain.heightRangeMetres = {0.0, 9000.0};
  TerrainAsset asset = test::makeAsset(walls, terrain);
  const glm::dvec3 eye{3.0, 2.0, 3.0}, target{100.0, 3000.0, 60.0};
  Scene cone = viewOf(terrain, eye, target, MarchMethod::Cone);
  cone.render.steps = ids::kConeStepsBeforeHierarchy;
  EXPECT_GT(test::renderWith(cone, asset).stats.budgetExhausted, 0)
      << "no ray crawls here: the case tests nothing";
  cone.render.steps = 0;
  const int pyramidMax =
      test::renderWith(viewOf(terrain, eye, target, MarchMethod::MaxMip), asset).stats.stepsMax;
  RenderOutput out = test::renderWith(cone, asset);
  EXPECT_EQ(out.stats.budgetExhausted, 0);
  // Cone alone crawls up to 300 steps here.
  EXPECT_LE(out.stats.stepsMax, ids::kConeStepsBeforeHierarchy + pyramidMax);
  expectExact(walls, asset, cone, "walls, along a wall's foot");
}

TEST(MarchStress, ANeedleBesideTheCameraIsHitExactly) {
  // A one-texel needle 500 m tall on a 1 m grid, the camera 0.5 m from it at its top's
  // height: a slope of 500:1, where a float rounding of 0.1 mm across is 5 cm up.
  const Heightfield needle =
      mapOf(65, 65, [](int x, int z) { return x == 32 && z == 32 ? 1.0f : 0.0f; });
  TerrainDesc terrain;
  terrain.sizeMetres = {64.0, 64.0};
  terrain.heightRangeMetres = {0.0, 500.0};
  TerrainAsset asset = test::makeAsset(needle, terrain);
  for (MarchMethod m : kExact)
    for (double dy : {-0.5, 0.0, 0.002})
      expectExact(needle, asset, viewOf(terrain, {-0.5, 500.0 + dy, 0.3}, {0.5, 499.0, -0.2}, m),
                  "needle, eye " + std::to_string(dy) + " m above its tip");
}

TEST(MarchStress, AShadowRayOutOfBudgetLetsNoLightThrough) {
  // Walls with the sun low behind them: with a budget of 12 steps many shadow rays run
  // out before they reach a wall. Where the primary ray hits the same point either way,
  // the starved image must be nowhere brighter than the full one: an exhausted shadow
  // ray counts as blocked.
  const Heightfield walls =
      mapOf(129, 129, [](int x, int z) { return ((x / 16) + (z / 16)) % 2 ? 1.0f : 0.0f; });
  TerrainDesc terrain;
  terrain.sizeMetres = {128.0, 128.0};
  terrain.heightRangeMetres = {0.0, 20.0};
  terrain.albedo = glm::dvec3(0.5);
  TerrainAsset asset = test::makeAsset(walls, terrain);
  for (MarchMethod m : kExact) {
    // Straight down, so that the primary rays finish in a few steps (a cone step to the
    // apex, or the pyramid's descent), while the low sun's rays cross many cells.
    Scene s = viewOf(terrain, {0.0, 400.0, 0.1}, {0.0, 0.0, 0.0}, m);
    s.camera.fovYDeg = 15.0;
    s.sun.shadows = true;
    s.sun.shadowMethod = ShadowMethod::Ray;  // the baked map has no budget to run out of
    s.sun.direction = glm::normalize(glm::dvec3(1.0, 0.15, 0.3));
    s.render.ao = false;
    const RenderOutput full = test::renderWith(s, asset);
    s.render.steps = 12;
    const RenderOutput starved = test::renderWith(s, asset);
    long compared = 0, darker = 0;
    for (int y = 0; y < s.render.height; ++y)
      for (int x = 0; x < s.render.width; ++x) {
        const float t0 = full.aux.at(x, y, 0), t1 = starved.aux.at(x, y, 0);
        if (t0 < 0.0f || t1 < 0.0f || std::abs(t0 - t1) > 1e-3f * t0) continue;
        ++compared;
        const float a = full.radiance.at(x, y, 0), b = starved.radiance.at(x, y, 0);
        EXPECT_LE(b, a * 1.001f + 1e-4f) << "light leaked at " << x << "," << y;
        darker += b < a * 0.9f;
      }
    EXPECT_GT(compared, 500) << methodName(m);
    EXPECT_GT(darker, 10) << "the budget of 12 should have starved some shadow rays";
  }
}

TEST(MarchStress, GrazingCamerasOnAndUnderARoughSurface) {
  // Rough value noise on 4 m cells, 300 m of relief. The camera stands 1 m above the
  // ground, exactly on it and 1 m under it (every ray then starts at or below the surface:
  // a hit at t = 0 for the reference and the GPU alike), looking level and 0.01 degrees
  // above and below level.
  const RoughMap map = roughMap(257, 23, 6, 1024.0, 300.0);
  const double x = -180.0, z = 140.0;
  const double ground = surfaceHeight(map.hf, map.asset.frame, x, z);
  const glm::dvec2 across(400.0, -240.0);  // to the target, metres in x and z
  for (double above : {1.0, 0.0, -1.0})
    for (double pitchDeg : {0.0, 0.01, -0.01})
      for (MarchMethod m : kExact) {
        const double y = ground + above;
        const glm::dvec3 target = {
            x + across.x, y + glm::length(across) * std::tan(glm::radians(pitchDeg)), z + across.y};
        expectExact(map.hf, map.asset, viewOf(map.terrain, {x, y, z}, target, m),
                    "eye " + std::to_string(above) + " m above the ground, pitch " +
                        std::to_string(pitchDeg));
      }
}

TEST(MarchStress, ARoughMapFromOneMetreToOneHundredKilometres) {
  // The same kind of map seen from 1 m, 100 m, 1 km, 10 km and 100 km above its highest
  // point, looking at its middle obliquely and straight down, with a view narrowed so
  // that the map fills the frame from far off.
  const RoughMap map = roughMap(129, 29, 5, 2048.0, 400.0);
  const Heightfield& rough = map.hf;
  const TerrainDesc& terrain = map.terrain;
  const TerrainAsset& asset = map.asset;
  const double top =
      asset.frame.worldHeight(*std::max_element(rough.values.begin(), rough.values.end()));
  for (double alt : {1.0, 100.0, 1e3, 1e4, 1e5})
    for (MarchMethod m : kExact) {
      const std::string at = "from " + std::to_string(int(alt)) + " m";
      Scene oblique = viewOf(terrain, {-700.0, top + alt, 700.0}, {0.0, 150.0, 0.0}, m);
      oblique.camera.fovYDeg =
          std::min(50.0, glm::degrees(2.0 * std::atan(1500.0 / std::max(alt, 1.0))));
      expectExact(rough, asset, oblique, at + ", oblique");
      Scene down = viewOf(terrain, {0.0, top + alt, 1e-3 * alt}, {0.0, 0.0, 0.0}, m);
      down.camera.fovYDeg =
          std::min(50.0, glm::degrees(2.0 * std::atan(800.0 / std::max(alt, 1.0))));
      expectExact(rough, asset, down, at + ", straight down");
    }
}

TEST(MarchStress, ErrorFallsAsTheBudgetGrows) {
  // Level over white noise, where a budget matters most: with cone's budget the holes
  // (rays out of budget) fall to 0 and never rise; with relaxed_binary's bisections the
  // mean depth error falls.
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Heightfield noise = mapOf(257, 257, [&](int, int) { return u(rng); });
  TerrainDesc terrain;
  terrain.sizeMetres = {256.0, 256.0};
  terrain.heightRangeMetres = {0.0, 300.0};
  TerrainAsset asset = test::makeAsset(noise, terrain);
  Scene s = viewOf(terrain, {-140.0, 200.0, -140.0}, {0.0, 150.0, 0.0}, MarchMethod::Cone);
  long lastHoles = std::numeric_limits<long>::max(), starvedHoles = -1;
  std::string trail;
  for (int steps : {8, 32, 128, 0}) {
    s.render.steps = steps;
    const RenderOutput out = test::renderWith(s, asset);
    const AccuracyReport r = measureAccuracy(s, noise, asset.frame, out.aux);
    trail += " " + std::to_string(steps) + ":" + std::to_string(r.holes);
    EXPECT_LE(r.holes, lastHoles) << "holes rose with the budget:" << trail;
    EXPECT_EQ(out.stats.nanPixels, 0);
    lastHoles = r.holes;
    if (starvedHoles < 0) starvedHoles = r.holes;
  }
  EXPECT_EQ(lastHoles, 0) << trail;
  EXPECT_GT(starvedHoles, 100) << "8 steps should starve many rays:" << trail;
  // relaxed_binary on rough but continuous ground (over white noise it skips needles,
  // which no bisection brings back; docs/benchmarks.md).
  const RoughMap map = roughMap(257, 41, 6, 256.0, 300.0);
  Scene r =
      viewOf(map.terrain, {-140.0, 250.0, -140.0}, {0.0, 60.0, 0.0}, MarchMethod::RelaxedBinary);
  std::vector<double> meanError;
  for (int bisections : {1, 4, 16}) {
    r.render.binarySteps = bisections;
    const RenderOutput out = test::renderWith(r, map.asset);
    meanError.push_back(measureAccuracy(r, map.hf, map.asset.frame, out.aux).depthErrorMeanTexels);
  }
  std::printf("relaxed_binary mean depth error, 1/4/16 bisections: %.3g %.3g %.3g texels\n",
              meanError[0], meanError[1], meanError[2]);
  EXPECT_LT(meanError[1], meanError[0]);
  EXPECT_LT(meanError[2], meanError[1]);
  EXPECT_LT(meanError[2], 0.05);
}

TEST(MarchStress, EveryRenderIsDeterministic) {
  // The same scene rendered twice in one process gives the same image, bit for bit, with
  // shadows, AO and 4 samples a pixel (its jitter is seeded by the pixel and sample).
  const RoughMap map = roughMap(129, 37, 5, 1024.0, 200.0);
  for (MarchMethod m : {MarchMethod::Cone, MarchMethod::MaxMip, MarchMethod::Relaxed}) {
    Scene s = viewOf(map.terrain, {-400.0, 260.0, 400.0}, {0.0, 60.0, 0.0}, m);
    s.sun.shadows = true;
    s.render.spp = 4;
    const RenderOutput a = test::renderWith(s, map.asset), b = test::renderWith(s, map.asset);
    ASSERT_EQ(a.radiance.pixels.size(), b.radiance.pixels.size());
    long differ = 0;
    for (size_t i = 0; i < a.radiance.pixels.size(); ++i)
      differ += a.radiance.pixels[i] != b.radiance.pixels[i];
    EXPECT_EQ(differ, 0) << methodName(m);
  }
}
