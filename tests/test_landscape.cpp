// The landscape's looks, by known answers and properties: smooth shading normals against
// an analytic surface, the skirt's apron at its analytic distance, water's known radiance
// over a uniform sky, water below everything changing nothing, and a colour map whose
// texels cover their cells.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gl_fixture.h"
#include "render/accuracy.h"
#include "render/camera.h"
#include "render/features.h"
#include "scene/enums.h"
#include "sky/atmosphere.h"
#include "terrain/scatter.h"
#include "test_util.h"

using namespace terra;

namespace {

constexpr double kPi = std::numbers::pi;

// A camera straight above (x, z), looking down, seeing about halfWidth metres either side
// of the centre at ground level.
Scene topDownScene(double x, double z, double height, double halfWidth, int pixels) {
  Scene s;
  s.camera.position = {x, height, z};
  s.camera.yawDeg = 0.0;
  s.camera.pitchDeg = -90.0;
  s.camera.fovYDeg = 2.0 * glm::degrees(std::atan(halfWidth / height));
  s.render.width = s.render.height = pixels;
  s.render.spp = 1;
  s.fog.densityPerMetre = 0.0;
  s.sky.type = SkyType::Gradient;
  s.sky.resolution = 32;
  s.atmosphere.aerialPerspective = false;  // the tests that want it turn it on
  return s;
}

double angleDeg(const glm::dvec3& a, const glm::dvec3& b) {
  return glm::degrees(
      std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)));
}

// The world point the centre ray of pixel (x, y) hit, from the record's t.
glm::dvec3 hitPoint(const Scene& s, const RenderOutput& out, int x, int y) {
  const CameraBasis cam = makeCamera(s.camera);
  const glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
  return cam.position + d * double(out.aux.at(x, y, 0));
}

}  // namespace

TEST(Landscape, ShadingNormalsAreSmoothAcrossCellsAndMatchTheAnalyticSurface) {
  // h = 50 + 20 sin(2 pi x / 160) cos(2 pi z / 200) metres on 10 m cells: slopes up to 38
  // degrees, 16 and 20 cells a wavelength. The patches' own normals jump at every cell
  // border; the shading normal must not, and must follow the analytic one.
  const int n = 41;
  const double cell = 10.0, kx = 2.0 * kPi / 160.0, kz = 2.0 * kPi / 200.0;
  auto height = [&](double x, double z) {
    return 50.0 + 20.0 * std::sin(kx * x) * std::cos(kz * z);
  };
  auto normal = [&](double x, double z) {
    const double dx = 20.0 * kx * std::cos(kx * x) * std::cos(kz * z);
    const double dz = -20.0 * kz * std::sin(kx * x) * std::sin(kz * z);
    return glm::normalize(glm::dvec3(-dx, 1.0, -dz));
  };
  Heightfield hf = makeFlatHeightfield(n, n, 0.0f);
  Scene s = topDownScene(3.0, -7.0, 2000.0, 120.0, 160);
  s.terrain.sizeMetres = {cell * (n - 1), cell * (n - 1)};
  s.terrain.heightRangeMetres = {0.0, 100.0};
  s.render.aovs = aovBit(Aov::N);
  const TerrainFrame frame = TerrainFrame::from(s.terrain, hf);
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x)
      hf.values[size_t(z) * n + x] =
          float(height(frame.minCorner.x + x * cell, frame.minCorner.y + z * cell) / 100.0);
  hf.rehash();
  RenderOutput out = test::renderWith(s, test::makeAsset(hf, s.terrain));
  ASSERT_FALSE(out.aovNormal.pixels.empty());

  double sumError = 0.0, maxError = 0.0, worstExcess = 0.0;
  int count = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x + 1 < s.render.width; ++x) {
      ASSERT_GE(out.aux.at(x, y, 0), 0.0f) << "miss at " << x << "," << y;
      const glm::dvec3 p = hitPoint(s, out, x, y), q = hitPoint(s, out, x + 1, y);
      auto shading = [&](int px) {
        return glm::dvec3(out.aovNormal.at(px, y, 0), out.aovNormal.at(px, y, 1),
                          out.aovNormal.at(px, y, 2));
      };
      const double error = angleDeg(shading(x), normal(p.x, p.z));
      sumError += error;
      maxError = std::max(maxError, error);
      // Between neighbouring pixels the shading normal turns by about as much as the
      // analytic one does: no jump where they straddle a cell border.
      const double turn = angleDeg(shading(x), shading(x + 1));
      const double analyticTurn = angleDeg(normal(p.x, p.z), normal(q.x, q.z));
      worstExcess = std::max(worstExcess, turn - analyticTurn);
      ++count;
    }
  std::printf(
      "shading normal vs analytic: mean %.3f deg, max %.3f deg; worst extra turn between "
      "neighbours %.3f deg\n",
      sumError / count, maxError, worstExcess);
  EXPECT_LT(sumError / count, 1.5);
  EXPECT_LT(maxError, 4.0);
  // A pixel is about 1.5 m here, a sixth of a cell: the patch normals jump by up to 9
  // degrees at borders.
  EXPECT_LT(worstExcess, 0.5);
}

TEST(Landscape, TheSkirtsApronLiesAtTheAnalyticDistanceAndVoidIsSky) {
  // A flat map at 10 m seen from well outside it: with the skirt, every downward ray
  // meets the plane y = the box's floor, on the map or on the apron beyond it.
  Scene s = topDownScene(0.0, 0.0, 400.0, 1.0, 96);
  s.camera.position = {3000.0, 400.0, 500.0};
  s.camera.pitchDeg = -25.0;
  s.camera.yawDeg = -90.0;  // looking west, at the map
  s.camera.fovYDeg = 60.0;
  s.terrain.sizeMetres = {2000.0, 1600.0};
  s.terrain.heightRangeMetres = {-50.0, 150.0};
  const Heightfield hf = makeFlatHeightfield(33, 27, 0.3f);
  const TerrainAsset asset = test::makeAsset(hf, s.terrain);
  const double floorY = asset.frame.boxMin.y;
  RenderOutput skirt = test::renderWith(s, asset);
  s.terrain.edge = TerrainEdge::Void;
  RenderOutput none = test::renderWith(s, test::makeAsset(hf, s.terrain));
  const CameraBasis cam = makeCamera(s.camera);
  int apron = 0, sky = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
      const double t = skirt.aux.at(x, y, 0);
      if (d.y >= 0.0) {
        EXPECT_LT(t, 0.0) << "hit above the horizon at " << x << "," << y;
        continue;
      }
      const double tPlane = (floorY - cam.position.y) / d.y;
      ASSERT_GE(t, 0.0) << "hole at " << x << "," << y;
      EXPECT_NEAR(t, tPlane, 2e-5 * tPlane) << x << "," << y;
      const glm::dvec3 p = cam.position + d * tPlane;
      if (std::abs(p.x) > 1001.0 || std::abs(p.z) > 801.0) {
        ++apron;
        EXPECT_LT(none.aux.at(x, y, 0), 0.0f)
            << "void edge hit beyond the map at " << x << "," << y;
        ++sky;
      }
    }
  EXPECT_GT(apron, 500);
  EXPECT_GT(sky, 500);
}

namespace {

// Water at 60 m over a flat bed at 10 m with albedo 0.5, under a uniform sky of radiance
// L and no sun, seen straight down through a narrow view: the reflection is F0 L and the
// transmitted light is the bed's (absorption 0) or the water body's (absorption 1000/m).
constexpr glm::dvec3 kSkyL{0.3, 0.5, 0.7};
constexpr glm::dvec3 kWaterColour{0.1, 0.2, 0.3};

RenderOutput renderStillWater(double absorptionPerMetre, double waveStrength) {
  Scene s = topDownScene(11.0, 13.0, 500.0, 20.0, 32);
  s.terrain.sizeMetres = {2000.0, 2000.0};
  s.terrain.heightRangeMetres = {0.0, 100.0};
  s.terrain.albedo = glm::dvec3(0.5);
  s.terrain.waterLevelMetres = 60.0;
  s.terrain.waterAbsorptionPerMetre = glm::dvec3(absorptionPerMetre);
  s.terrain.waterColour = kWaterColour;
  s.terrain.waveStrength = waveStrength;
  s.sun.intensity = 0.0;
  s.sky.zenith = s.sky.horizon = s.sky.ground = kSkyL;
  s.sky.sunDisc = false;
  s.render.ao = false;
  return test::renderWith(s, test::makeAsset(makeFlatHeightfield(9, 9, 0.1f), s.terrain));
}

}  // namespace

TEST(Landscape, StillWaterSeenFromAboveHasItsKnownRadiance) {
  // Straight down, Schlick's Fresnel is F0 = 0.02 (the view is within 2.3 degrees of
  // the normal: 1e-13 more).
  const double f0 = 0.02;
  const RenderOutput deep = renderStillWater(1000.0, 0.0);
  const RenderOutput clear = renderStillWater(0.0, 0.0);
  for (int c = 0; c < 3; ++c) {
    const double body = f0 * kSkyL[c] + (1.0 - f0) * kWaterColour[c] * kSkyL[c];
    const double bed = f0 * kSkyL[c] + (1.0 - f0) * 0.5 * kSkyL[c];
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        EXPECT_NEAR(deep.radiance.at(x, y, c), body, 2e-3 * body)
            << x << "," << y << " channel " << c;
        EXPECT_NEAR(clear.radiance.at(x, y, c), bed, 2e-3 * bed)
            << x << "," << y << " channel " << c;
      }
  }
  // Waves scatter the view across the uniform sky and bed, so the mean barely moves; the
  // image stays finite.
  const RenderOutput waves = renderStillWater(0.2, 2.0);
  EXPECT_EQ(waves.stats.nanPixels, 0);
}

namespace {

// A top-down view (topDownScene) of a bed 1 m under clear, still water on a 640 m map of
// heights 0 to 100 m, albedo 0.5, no AO: the bed's shadow tests below.
Scene clearWaterScene(double x, double z, double height, double halfWidth, int pixels) {
  Scene s = topDownScene(x, z, height, halfWidth, pixels);
  s.terrain.sizeMetres = {640.0, 640.0};
  s.terrain.heightRangeMetres = {0.0, 100.0};
  s.terrain.albedo = glm::dvec3(0.5);
  s.terrain.waterLevelMetres = 11.0;
  s.terrain.waterAbsorptionPerMetre = glm::dvec3(0.01);
  s.terrain.waveStrength = 0.0;
  s.render.ao = false;
  return s;
}

}  // namespace

TEST(Landscape, TheBedUnderWaterLiesInTheTerrainsShadow) {
  // A flat bed 1 m under clear water, a wall 90 m high across the middle, the sun low
  // (20 degrees) beyond the wall's +x side: the bed on the -x side, within 247 m of the
  // wall, is in its shadow and lit by the sky alone; the bed on the +x side has the sun.
  const int n = 65;
  Heightfield hf = makeFlatHeightfield(n, n, 0.1f);
  for (int z = 0; z < n; ++z)
    for (int x = 31; x <= 33; ++x) hf.values[size_t(z) * n + x] = 1.0f;
  Scene s = clearWaterScene(0.0, 0.0, 400.0, 200.0, 64);
  s.sun.direction = {std::cos(glm::radians(20.0)), std::sin(glm::radians(20.0)), 0.0};
  const RenderOutput out = test::renderWith(s, test::makeAsset(hf, s.terrain));
  // Columns 8 and 56 of 64: 150 m either side of the wall.
  double shaded = 0.0, lit = 0.0;
  for (int y = 8; y < 56; ++y) {
    shaded += out.radiance.at(8, y, 1);
    lit += out.radiance.at(56, y, 1);
  }
  EXPECT_LT(shaded, 0.6 * lit) << "the bed behind the wall should be in its shadow";
  EXPECT_GT(shaded, 0.0);
  EXPECT_EQ(out.stats.nanPixels, 0);
}

TEST(Landscape, TheBedUnderWaterLiesInTheObjectsShadow) {
  // A flat bed 1 m under clear water and a pillar 20 m high standing in it at x = 0, the
  // sun 45 degrees up beyond its +x side: the bed from x = -1 to -21 (the pillar's
  // shadow) gets the sky's light alone. Seen straight down from over x = -11, the pillar
  // out of view; the same view with the pillar moved far away is all lit bed.
  Scene s = clearWaterScene(-11.0, 0.0, 60.0, 6.0, 32);
  s.sun.direction = glm::normalize(glm::dvec3(1.0, 1.0, 0.0));
  s.materials = {MaterialDesc{"white"}};
  SdfObjectDesc pillar;
  pillar.type = SdfType::Box;
  pillar.size = {2.0, 20.0, 20.0};
  pillar.position = {0.0, 20.0, 0.0};  // from the bed (10 m) up to 30 m
  s.objects = {pillar};
  const TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 65, 0.1f), s.terrain);
  const RenderOutput shaded = test::renderWith(s, asset);
  s.objects[0].position.z = 200.0;
  const RenderOutput open = test::renderWith(s, asset);
  double inShadow = 0.0, inSun = 0.0;
  for (int y = 4; y < 28; ++y)
    for (int x = 4; x < 28; ++x) {
      inShadow += shaded.radiance.at(x, y, 1);
      inSun += open.radiance.at(x, y, 1);
    }
  std::printf("bed radiance: in the pillar's shadow %.4f, in the sun %.4f\n", inShadow, inSun);
  EXPECT_LT(inShadow, 0.6 * inSun) << "the bed behind the pillar should be in its shadow";
  EXPECT_GT(inShadow, 0.0);
  EXPECT_EQ(shaded.stats.nanPixels, 0);
}

TEST(Landscape, CloudsShadeTheSunlitGroundInPatches) {
  // A flat plane seen straight down from 900 m, under a layer of 400 m clouds at
  // 1500 m with the sun high: with sky.clouds.shadows the image is nowhere brighter, and
  // darker by a third or more in patches. (Coverage 0.3 shades 50-60% of the view by a
  // third, wherever the camera stands; at 0.5, 87-93%, too near the bound below.)
  Scene s;
  s.camera.position = {0.0, 900.0, 0.0};
  s.camera.lookAt = {0.0, 0.0, 0.01};
  s.camera.hasLookAt = true;
  s.camera.fovYDeg = 70.0;
  s.terrain.albedo = glm::dvec3(0.5);
  s.render.width = 64;
  s.render.height = 64;
  s.render.spp = 1;
  s.render.ao = false;
  s.sky.resolution = 32;
  s.sky.clouds.coverage = 0.3;
  s.sky.clouds.scaleMetres = 400.0;
  s.sun.direction = glm::normalize(glm::dvec3(0.2, 1.0, 0.1));
  const TerrainAsset asset = test::makeAsset(makeFlatHeightfield(2, 2, 0.0f), s.terrain);
  s.sky.clouds.shadows = false;
  const RenderOutput lit = test::renderWith(s, asset);
  s.sky.clouds.shadows = true;
  const RenderOutput shaded = test::renderWith(s, asset);
  EXPECT_GT(shaded.stats.cloudShadowMs, 0.0);
  long darker = 0, pixels = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float a = lit.radiance.at(x, y, 1), b = shaded.radiance.at(x, y, 1);
      EXPECT_LE(b, a * 1.0001f) << x << "," << y;
      darker += b < a * 0.67f;
      ++pixels;
    }
  EXPECT_GT(darker, pixels / 10);
  EXPECT_LT(darker, pixels * 9 / 10);
  EXPECT_EQ(shaded.stats.nanPixels, 0);
}

TEST(Landscape, WaterBelowEverythingChangesNothing) {
  Scene s;
  s.camera.position = {-900.0, 420.0, 900.0};
  s.camera.lookAt = {200.0, 100.0, -200.0};
  s.camera.hasLookAt = true;
  s.terrain.sizeMetres = {3000.0, 3000.0};
  s.terrain.heightRangeMetres = {20.0, 500.0};
  s.render.width = 96;
  s.render.height = 54;
  s.render.spp = 1;
  s.sky.resolution = 32;
  const Heightfield hf = test::randomHeightfield(65, 65, 7);
  const TerrainAsset asset = test::makeAsset(hf, s.terrain);
  const RenderOutput dry = test::renderWith(s, asset);
  s.terrain.waterLevelMetres = asset.frame.boxMin.y - 1.0;
  const RenderOutput wet = test::renderWith(s, asset);
  double worst = 0.0;
  for (size_t i = 0; i < dry.radiance.pixels.size(); ++i)
    worst = std::max(worst, double(std::abs(dry.radiance.pixels[i] - wet.radiance.pixels[i])));
  EXPECT_LT(worst, 1e-5);
  // And water over part of it does change the image.
  s.terrain.waterLevelMetres = 0.5 * (asset.frame.boxMin.y + asset.frame.boxMax.y);
  const RenderOutput flooded = test::renderWith(s, asset);
  int changed = 0;
  for (size_t i = 0; i < dry.radiance.pixels.size(); ++i)
    changed += std::abs(dry.radiance.pixels[i] - flooded.radiance.pixels[i]) > 1e-3f;
  EXPECT_GT(changed, 300);
}

TEST(Landscape, ColourMapTexelsCoverTheirCells) {
  // A 4x4 colour map over 5x5 samples (100 m cells, the map spans x = -200 ... 200): its
  // two western columns red, the eastern two blue. Texel k covers cell k, so bilinear
  // filtering blends only between the texel centres at x = -50 and 50.
  test::TempDir dir;
  Image map = makeImage(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) map.at(x, y, x < 2 ? 0 : 2) = 1.0f;
  const std::string path = dir.file("halves.png");
  writePng8(path, map);
  Scene s = topDownScene(0.0, 0.0, 3000.0, 190.0, 64);
  s.terrain.sizeMetres = {400.0, 400.0};
  s.terrain.colourMap = path;
  s.render.aovs = aovBit(Aov::Albedo);
  const Heightfield hf = makeFlatHeightfield(5, 5, 0.5f);
  RenderOutput out = test::renderWith(s, test::makeAsset(hf, s.terrain));
  int red = 0, blue = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double wx = hitPoint(s, out, x, y).x;
      const float r = out.aovAlbedo.at(x, y, 0), b = out.aovAlbedo.at(x, y, 2);
      if (wx < -52.0) {
        EXPECT_GT(r, 20.0f * b) << "not red at x = " << wx;
        ++red;
      } else if (wx > 52.0) {
        EXPECT_GT(b, 20.0f * r) << "not blue at x = " << wx;
        ++blue;
      }
    }
  EXPECT_GT(red, 1000);
  EXPECT_GT(blue, 1000);
  // Weight 0 is the palette alone, as without the map.
  s.terrain.colourMapWeight = 0.0;
  const RenderOutput weightless = test::renderWith(s, test::makeAsset(hf, s.terrain));
  s.terrain.colourMap.clear();
  const RenderOutput without = test::renderWith(s, test::makeAsset(hf, s.terrain));
  for (size_t i = 0; i < without.radiance.pixels.size(); ++i)
    ASSERT_EQ(weightless.radiance.pixels[i], without.radiance.pixels[i]) << i;
}

TEST(Landscape, AerialPerspectiveIsTheClosedFormTransmittanceAndTheSkysLight) {
  // Straight down through the exponential atmosphere onto flat ground at 10 m under a
  // uniform sky L: the pixel is G T + L (1 - T), with G the ground's radiance without
  // air and T = exp(-sum beta H (exp(-y0 / H) - exp(-y1 / H))) per channel. From 0.5 m
  // up it is the identity.
  using namespace atmosphere;
  auto render = [](double eyeHeight, bool air) {
    Scene s = topDownScene(5.0, 5.0, eyeHeight, 0.02 * (eyeHeight - 10.0), 8);
    s.terrain.sizeMetres = {4000.0, 4000.0};
    s.terrain.heightRangeMetres = {0.0, 100.0};
    s.terrain.albedo = glm::dvec3(0.5);
    s.sun.intensity = 0.0;
    s.sky.zenith = s.sky.horizon = s.sky.ground = kSkyL;
    s.sky.sunDisc = false;
    s.render.ao = false;
    s.atmosphere.aerialPerspective = air;
    s.atmosphere.density = 3.0;
    return test::renderWith(s, test::makeAsset(makeFlatHeightfield(5, 5, 0.1f), s.terrain));
  };
  const double y0 = 10.0, y1 = 4000.0, turbidity = Scene().sky.turbidity;
  const RenderOutput dry = render(y1, false), wet = render(y1, true);
  for (int c = 0; c < 3; ++c) {
    const double rayleigh =
        kRayleighScattering[c] * kRayleighScaleHeightMetres *
        (std::exp(-y0 / kRayleighScaleHeightMetres) - std::exp(-y1 / kRayleighScaleHeightMetres));
    const double mie =
        kMieScatteringPerTurbidity * turbidity * kMieExtinctionPerScattering *
        kMieScaleHeightMetres *
        (std::exp(-y0 / kMieScaleHeightMetres) - std::exp(-y1 / kMieScaleHeightMetres));
    const double t = std::exp(-3.0 * (rayleigh + mie));
    const double ground = dry.radiance.at(4, 4, c);
    const double expected = ground * t + kSkyL[c] * (1.0 - t);
    EXPECT_NEAR(wet.radiance.at(4, 4, c), expected, 2e-3 * expected)
        << "channel " << c << ", T " << t;
    EXPECT_GT(std::abs(expected - ground), 0.01 * ground)
        << "the test must see the air, channel " << c;
  }
  const RenderOutput nearDry = render(10.5, false), nearWet = render(10.5, true);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(nearWet.radiance.at(4, 4, c), nearDry.radiance.at(4, 4, c), 1e-4);
}

namespace {

// The largest difference between two renders' radiance values.
double largestRadianceDifference(const RenderOutput& a, const RenderOutput& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.radiance.pixels.size(); ++i)
    worst = std::max(worst, double(std::abs(a.radiance.pixels[i] - b.radiance.pixels[i])));
  return worst;
}

// Over the pixels where base's primary ray met the terrain: how many other changes by
// more than `relative` of their RGB sum, and the ratio of other's sum to base's.
struct TerrainChange {
  int changed = 0, terrain = 0;
  double ratio = 1.0;
};

TerrainChange terrainChange(const RenderOutput& base, const RenderOutput& other, double relative) {
  TerrainChange c;
  double sumBase = 0.0, sumOther = 0.0;
  for (int y = 0; y < base.radiance.height; ++y)
    for (int x = 0; x < base.radiance.width; ++x) {
      if (base.aux.at(x, y, kAuxTerrainT) < 0.0f) continue;
      ++c.terrain;
      double a = 0.0, b = 0.0;
      for (int ch = 0; ch < 3; ++ch)
        a += base.radiance.at(x, y, ch), b += other.radiance.at(x, y, ch);
      sumBase += a, sumOther += b;
      c.changed += std::abs(a - b) > relative * a;
    }
  c.ratio = sumBase > 0.0 ? sumOther / sumBase : 1.0;
  return c;
}

}  // namespace

// terrain.materials.detail: micro-relief in the shading only. Seen from far enough that
// every octave is finer than the pixels, it is gone; close up it changes most pixels
// but not their mean brightness, and never where the rays hit.
TEST(Landscape, MicroReliefFadesWithTheFootprintAndLeavesTheSurfaceAlone) {
  Scene far = topDownScene(0.0, 0.0, 30000.0, 1400.0, 48);  // about 58 m a pixel
  far.terrain.sizeMetres = {3000.0, 3000.0};                // 46.9 m cells
  far.terrain.heightRangeMetres = {0.0, 400.0};
  const Heightfield hf = test::randomHeightfield(65, 65, 11);
  const TerrainAsset asset = test::makeAsset(hf, far.terrain);
  auto render = [&](Scene s, double detail) {
    s.terrain.materials.detail = detail;
    return test::renderWith(s, asset);
  };
  EXPECT_LT(largestRadianceDifference(render(far, 0.0), render(far, 0.5)), 1e-6)
      << "the relief should have faded out at this footprint";

  Scene near = far;
  near.camera.position = {0.0, 600.0, 400.0};
  near.camera.lookAt = {0.0, 200.0, -200.0};
  near.camera.hasLookAt = true;
  near.camera.fovYDeg = 40.0;
  near.render.width = 96;
  near.render.height = 54;
  const RenderOutput plain = render(near, 0.0), bumpy = render(near, 0.5);
  EXPECT_EQ(plain.aux.pixels, bumpy.aux.pixels);  // the same hits, steps and distances
  const TerrainChange change = terrainChange(plain, bumpy, 0.01);
  ASSERT_GT(change.terrain, 1000);
  EXPECT_GT(change.changed, change.terrain / 3);  // measured 42%: the far half has faded
  EXPECT_NEAR(change.ratio, 1.0, 0.05);
  EXPECT_EQ(bumpy.stats.nanPixels, 0);
}

// The terrain's colour variation (terrain.materials.colour_variation), on a steep face of
// rock: patches and streaks in the albedo only, so the hits are those of plain rock; seen
// from afar, where even the 60 m patches span under two pixels, it has faded out to
// exactly the palette; near, it changes most of the rock's pixels (measured 84% by more
// than 5%) while keeping their mean within a fifth.
TEST(Landscape, ColourVariationVariesRockNearAndFadesToThePaletteFarAway) {
  Scene far = topDownScene(0.0, 0.0, 30000.0, 1400.0, 48);  // about 58 m a pixel
  far.terrain.sizeMetres = {3000.0, 3000.0};
  far.terrain.heightRangeMetres = {0.0, 6000.0};
  // A face rising along z at about 1.6:1, roughened: rock nearly everywhere.
  Heightfield hf = test::randomHeightfield(65, 65, 11);
  for (int z = 0; z < hf.height; ++z)
    for (int x = 0; x < hf.width; ++x)
      hf.values[size_t(z) * hf.width + x] =
          0.8f * float(z) / float(hf.height - 1) + 0.1f * hf.values[size_t(z) * hf.width + x];
  hf.rehash();
  const TerrainAsset asset = test::makeAsset(hf, far.terrain);
  auto render = [&](Scene s, double variation) {
    s.terrain.materials.colourVariation = variation;
    return test::renderWith(s, asset);
  };
  EXPECT_LT(largestRadianceDifference(render(far, 0.0), render(far, 1.0)), 1e-6)
      << "the variation should have faded out at this footprint";

  // Near: the face from its foot, about 4 m a pixel.
  Scene near = far;
  near.camera.position = {0.0, 3200.0, -900.0};
  near.camera.lookAt = {0.0, 2600.0, 200.0};
  near.camera.hasLookAt = true;
  near.camera.fovYDeg = 40.0;
  near.render.width = 192;
  near.render.height = 108;
  const RenderOutput plain = render(near, 0.0), varied = render(near, 1.0);
  EXPECT_EQ(plain.aux.pixels, varied.aux.pixels);  // the same hits, steps and distances
  const TerrainChange change = terrainChange(plain, varied, 0.05);
  std::printf(
      "colour variation: %d of %d terrain pixels changed by more than 5%%, mean ratio %.3f\n",
      change.changed, change.terrain, change.ratio);
  ASSERT_GT(change.terrain, 1000);
  EXPECT_GT(change.changed, change.terrain / 2);
  EXPECT_NEAR(change.ratio, 1.0, 0.2);
  EXPECT_EQ(varied.stats.nanPixels, 0);
}

// The sun's shadow from the baked map (sun.shadow_method = map, terrain/sun_shadow.h)
// against the exact shadow ray per pixel, under a low sun over rough terrain: the same
// image but where a shadow's edge crosses a pixel. (The map's visibility against the exact
// ray at points, on the CPU: tests/test_sun_shadow.cpp.)
TEST(Landscape, TheSunsShadowMapShadowsAsTheExactRayDoes) {
  Scene s;
  s.camera.position = {-700.0, 1400.0, 700.0};
  s.camera.lookAt = {150.0, 700.0, -150.0};
  s.camera.hasLookAt = true;
  s.terrain.sizeMetres = {3000.0, 3000.0};
  s.terrain.heightRangeMetres = {0.0, 1500.0};
  s.sun.direction = glm::normalize(glm::dvec3(-0.8, 0.15, 0.3));
  s.render.width = 160;
  s.render.height = 90;
  s.render.spp = 1;
  s.sky.resolution = 32;
  const Heightfield hf = test::randomHeightfield(129, 129, 23, 5);
  const TerrainAsset asset = test::makeAsset(hf, s.terrain);
  auto render = [&](ShadowMethod method, bool shadows) {
    Scene v = s;
    v.sun.shadowMethod = method;
    v.sun.shadows = shadows;
    return test::renderWith(v, asset);
  };
  const RenderOutput ray = render(ShadowMethod::Ray, true), map = render(ShadowMethod::Map, true);
  const RenderOutput unshadowed = render(ShadowMethod::Ray, false);
  EXPECT_EQ(ray.aux.pixels, map.aux.pixels);  // the same primary hits
  auto luminance = [](const RenderOutput& o, int x, int y) {
    return o.radiance.at(x, y, 0) + o.radiance.at(x, y, 1) + o.radiance.at(x, y, 2);
  };
  int differ = 0, shadowed = 0, terrain = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      if (ray.aux.at(x, y, kAuxTerrainT) < 0.0f) continue;
      ++terrain;
      const float a = luminance(ray, x, y), b = luminance(map, x, y);
      differ += std::abs(a - b) > 0.02f * a;
      shadowed += luminance(unshadowed, x, y) > 1.2f * a;
    }
  std::printf("sun shadow map: %d of %d terrain pixels differ from the exact ray's, %d shadowed\n",
              differ, terrain, shadowed);
  ASSERT_GT(terrain, 8000);
  EXPECT_GT(shadowed, terrain / 10);  // the view must hold shadows to compare
  EXPECT_LT(differ, terrain / 100);
  EXPECT_GT(map.stats.sunShadowMs, 0.0);
  EXPECT_EQ(map.stats.nanPixels, 0);
}

// terrain.edge = clamp: beyond the map the border's heights continue outwards. Known
// answers first: a ramp rising along z, seen straight down from beyond its +x side and
// beyond its corner, lies at the border's height of that z (and the corner's); void
// shows nothing there. Then every ray of views from outside, grazing and from under the
// clamped ground against the exact CPU reference (terrain/reference.h intersectClamp).
TEST(Landscape, TheClampedEdgeContinuesTheBorderAndMatchesTheReference) {
  TerrainDesc terrain;
  terrain.sizeMetres = {640.0, 640.0};  // x, z in -320 ... 320, 10 m cells
  terrain.heightRangeMetres = {0.0, 200.0};
  terrain.edge = TerrainEdge::Clamp;
  Heightfield ramp = makeFlatHeightfield(65, 65, 0.0f);
  for (int z = 0; z < 65; ++z)
    for (int x = 0; x < 65; ++x) ramp.values[size_t(z) * 65 + x] = float(z) / 64.0f;
  ramp.rehash();
  const TerrainAsset rampAsset = test::makeAsset(ramp, terrain);
  for (const glm::dvec2& at :
       {glm::dvec2(900.0, 100.0), glm::dvec2(-700.0, -250.0), glm::dvec2(800.0, 900.0)}) {
    Scene s = topDownScene(at.x, at.y, 1000.0, 2.0, 9);
    s.terrain = terrain;
    const RenderOutput out = test::renderWith(s, rampAsset);
    // The ramp's height at the border: 200 m x (z + 320) / 640, z clamped to the map.
    const double ground = 200.0 * (std::clamp(at.y, -320.0, 320.0) + 320.0) / 640.0;
    EXPECT_NEAR(out.aux.at(4, 4, kAuxTerrainT), 1000.0 - ground, 1e-2)
        << "beyond the map at " << at.x << ", " << at.y;
    s.terrain.edge = TerrainEdge::Void;
    EXPECT_LT(test::renderWith(s, rampAsset).aux.at(4, 4, kAuxTerrainT), 0.0f)
        << "void shows nothing";
  }

  const Heightfield rough = test::randomHeightfield(129, 129, 31, 6);
  terrain.heightRangeMetres = {0.0, 300.0};
  const TerrainAsset asset = test::makeAsset(rough, terrain);
  struct View {
    glm::dvec3 from, to;
    const char* name;
  };
  for (const View& v :
       {View{{-1200.0, 420.0, 900.0}, {0.0, 100.0, 0.0}, "from outside, oblique"},
        View{{0.0, 250.0, 0.0}, {3000.0, 240.0, -2500.0}, "from over the map, grazing"},
        View{{900.0, 5.0, -100.0}, {2000.0, 30.0, 400.0}, "low down outside"},
        View{{1500.0, -20.0, 40.0}, {0.0, 0.0, 0.0}, "under the clamped ground"}})
    for (MarchMethod m : {MarchMethod::Cone, MarchMethod::MaxMip}) {
      Scene s;
      s.terrain = terrain;
      s.camera.position = v.from;
      s.camera.lookAt = v.to;
      s.camera.hasLookAt = true;
      s.render.method = m;
      s.render.width = 96;
      s.render.height = 54;
      s.render.spp = 1;
      s.sky.resolution = 32;
      const RenderOutput out = test::renderWith(s, asset);
      const AccuracyReport r = measureAccuracy(s, rough, asset.frame, out.aux);
      EXPECT_EQ(r.holes, 0) << v.name << " " << enumName(m);
      EXPECT_EQ(r.falseHits, 0) << v.name << " " << enumName(m);
      EXPECT_GT(r.referenceHits, 500) << v.name;
      EXPECT_EQ(out.stats.budgetExhausted, 0) << v.name;
      EXPECT_EQ(out.stats.nanPixels, 0) << v.name;
    }
}

// Vegetation (terrain.scatter): the GPU's crowns against the exact CPU reference
// (terrain/scatter.h) through terramarch accuracy's own check, from above, grazing and
// from among their trunks, read from the baked table and drawn in the shader alike;
// and a layer that finds no ground to stand on (its altitude band above the map) or has
// density 0 changes nothing.
TEST(Landscape, ScatteredTreesMatchTheReferenceAndALayerWithNoGroundChangesNothing) {
  TerrainDesc terrain;
  terrain.sizeMetres = {1280.0, 1280.0};
  terrain.heightRangeMetres = {0.0, 150.0};
  ScatterLayerDesc conifers, broadleaves;
  conifers.spacingMetres = 9.0;
  conifers.heightMetres = 14.0;
  conifers.maxSlope = 1.5;
  broadleaves.kind = TreeKind::Broadleaf;
  broadleaves.spacingMetres = 13.0;
  broadleaves.heightMetres = 10.0;
  broadleaves.density = 0.5;
  broadleaves.seed = 4;
  terrain.scatter = {conifers, broadleaves};
  const Heightfield hf = test::randomHeightfield(129, 129, 17, 5);
  const TerrainAsset asset = test::makeAsset(hf, terrain);
  struct View {
    glm::dvec3 from, to;
    const char* name;
  };
  // Among the trees, 2 m over the ground, looking level: their trunks.
  const double eyeGround = surfaceHeight(hf, asset.frame, -40.0, 20.0);
  int trunkViewTrees = 0;
  for (const View& v :
       {View{{-300.0, 260.0, 300.0}, {100.0, 60.0, -100.0}, "oblique"},
        View{{-500.0, 95.0, 0.0}, {400.0, 70.0, 50.0}, "grazing over the canopy"},
        View{{0.0, 600.0, 0.1}, {0.0, 0.0, 0.0}, "from above"},
        View{{-40.0, eyeGround + 2.0, 20.0}, {300.0, eyeGround + 2.0, 60.0}, "among the trunks"}}) {
    Scene s;
    s.terrain = terrain;
    s.camera.position = v.from;
    s.camera.lookAt = v.to;
    s.camera.hasLookAt = true;
    s.render.width = 96;
    s.render.height = 54;
    s.render.spp = 1;
    s.sky.resolution = 32;
    s.render.aovs = aovBit(Aov::N) | aovBit(Aov::Id) | aovBit(Aov::Albedo);
    const RenderOutput out = test::renderWith(s, asset);
    const AccuracyReport r = measureAccuracy(s, hf, asset.frame, out.aux);
    EXPECT_EQ(r.holes, 0) << v.name;
    EXPECT_EQ(r.falseHits, 0) << v.name;
    EXPECT_LT(r.depthErrorMaxTexels, 0.05) << v.name;
    EXPECT_EQ(out.stats.nanPixels, 0) << v.name;
    // The same trees drawn in the shader, as a map too large for their table has them.
    Scene drawn = s;
    drawn.render.disabledFeatures = kFeatureScatterTable;
    const RenderOutput drawnOut = test::renderWith(drawn, asset);
    const AccuracyReport drawnReport = measureAccuracy(drawn, hf, asset.frame, drawnOut.aux);
    EXPECT_EQ(drawnReport.holes, 0) << v.name << ", drawn";
    EXPECT_EQ(drawnReport.falseHits, 0) << v.name << ", drawn";
    EXPECT_LT(drawnReport.depthErrorMaxTexels, 0.05) << v.name << ", drawn";
    int apart = 0;
    for (size_t i = 0; i < out.radiance.pixels.size(); ++i)
      apart += std::abs(out.radiance.pixels[i] - drawnOut.radiance.pixels[i]) >
               1e-3f * (1.0f + out.radiance.pixels[i]);
    EXPECT_LE(apart, 3) << v.name << ": the table's trees and the drawn ones";
    // The trees are there: without them the view's hits are farther.
    Scene bare = s;
    bare.terrain.scatter.clear();
    const RenderOutput without = test::renderWith(bare, asset);
    int nearer = 0;
    for (int y = 0; y < s.render.height; ++y)
      for (int x = 0; x < s.render.width; ++x) {
        const bool crown =
            out.aux.at(x, y, kAuxTerrainT) < without.aux.at(x, y, kAuxTerrainT) - 0.5f;
        nearer += crown;
        // The AOVs report the tree where it is nearer: its id, its layer, its foliage or
        // bark and a normal of its own; elsewhere (where the ground's distance is the
        // bare terrain's, so not a trunk where it meets the ground) the ground.
        const float id = out.aovNormal.at(x, y, 3);
        if (crown) {
          EXPECT_EQ(id, float(ids::kAovIdTree)) << v.name << " " << x << "," << y;
          const float layer = out.aovAlbedo.at(x, y, 3);
          EXPECT_TRUE(layer == 0.0f || layer == 1.0f) << v.name << " " << x << "," << y;
          EXPECT_GT(out.aovAlbedo.at(x, y, 1), out.aovAlbedo.at(x, y, 2)) << "foliage or bark";
        } else if (std::abs(out.aux.at(x, y, kAuxTerrainT) - without.aux.at(x, y, kAuxTerrainT)) <
                   1e-5f * without.aux.at(x, y, kAuxTerrainT)) {
          EXPECT_EQ(id, float(ids::kAovIdTerrain)) << v.name << " " << x << "," << y;
        }
      }
    EXPECT_GT(nearer, 200) << v.name;
    if (std::string(v.name) == "among the trunks") {
      // Bark (brown, red over green by more than foliage's) where a trunk is the nearest.
      for (int y = 0; y < s.render.height; ++y)
        for (int x = 0; x < s.render.width; ++x)
          trunkViewTrees += out.aovNormal.at(x, y, 3) == float(ids::kAovIdTree) &&
                            out.aovAlbedo.at(x, y, 0) > 0.9f * out.aovAlbedo.at(x, y, 1);
    }
  }
  EXPECT_GT(trunkViewTrees, 20) << "trunks among the trees";

  Scene s;
  s.terrain = terrain;
  s.camera.position = {-300.0, 260.0, 300.0};
  s.camera.lookAt = {100.0, 60.0, -100.0};
  s.camera.hasLookAt = true;
  s.render.width = 96;
  s.render.height = 54;
  s.render.spp = 1;
  s.sky.resolution = 32;
  Scene bare = s;
  bare.terrain.scatter.clear();
  const RenderOutput plain = test::renderWith(bare, asset);
  for (int variant = 0; variant < 2; ++variant) {
    Scene none = s;
    for (ScatterLayerDesc& l : none.terrain.scatter) {
      if (variant == 0)
        l.density = 0.0;
      else
        l.altitudeMetres = {1000.0, 2000.0};
    }
    const RenderOutput out = test::renderWith(none, asset);
    EXPECT_EQ(out.aux.pixels, plain.aux.pixels) << variant;
    double worst = 0.0;
    for (size_t i = 0; i < plain.radiance.pixels.size(); ++i)
      worst = std::max(worst, double(std::abs(plain.radiance.pixels[i] - out.radiance.pixels[i])));
    EXPECT_LT(worst, 1e-5) << (variant == 0 ? "density 0" : "no ground in the band");
  }
}

// The trees' shadows under a low sun against the exact CPU reference: flat ground seen
// from above, tall trees on small cells, a sun 4 degrees up whose shadows reach some 25
// cells; each ground pixel away from a shadow's edge is lit in the image where the
// reference's ray towards the sun meets no tree (terrain/scatter.h), and dark where it
// does. (Their walk was once cut at 24 cells a layer, which shortened such shadows.)
TEST(Landscape, TreeShadowsUnderALowSunMatchTheReference) {
  TerrainDesc terrain;
  terrain.sizeMetres = {640.0, 640.0};
  terrain.heightRangeMetres = {0.0, 100.0};
  terrain.albedo = glm::dvec3(0.5);
  ScatterLayerDesc trees;
  trees.spacingMetres = 4.0;
  trees.heightMetres = 20.0;
  trees.crownWidthMetres = 3.0;
  trees.density = 0.01;
  trees.variation = 0.0;
  trees.maxSlope = 10.0;
  terrain.scatter = {trees};
  const Heightfield hf = makeFlatHeightfield(65, 65, 0.5f);
  const TerrainAsset asset = test::makeAsset(hf, terrain);
  Scene s;
  s.terrain = terrain;
  s.sun.direction = glm::normalize(glm::dvec3(std::cos(0.07), std::tan(0.07), 0.0));
  s.sun.intensity = 40.0;
  s.fog.densityPerMetre = 0.0;
  s.render.ao = false;
  s.camera.position = {0.0, 700.0, 0.01};
  s.camera.lookAt = {0.0, 0.0, 0.0};
  s.camera.hasLookAt = true;
  s.camera.fovYDeg = 14.0;
  s.render.width = 160;
  s.render.height = 90;
  s.render.spp = 1;
  s.sky.resolution = 32;
  s.render.aovs = aovBit(Aov::Id);
  const RenderOutput out = test::renderWith(s, asset);
  const CameraBasis cam = makeCamera(s.camera);
  const glm::dvec3 l = glm::normalize(s.sun.direction);
  // Per pixel: -1 not bare ground, 0 lit, 1 shadowed, by the reference.
  std::vector<int> shadowed(size_t(s.render.width) * s.render.height, -1);
  std::vector<double> luminance(shadowed.size());
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const size_t i = size_t(y) * s.render.width + x;
      luminance[i] = 0.2126 * out.radiance.at(x, y, 0) + 0.7152 * out.radiance.at(x, y, 1) +
                     0.0722 * out.radiance.at(x, y, 2);
      if (out.aovNormal.at(x, y, 3) != float(ids::kAovIdTerrain)) continue;
      const glm::dvec3 p =
          cam.position + primaryRayDirection(cam, x, y, s.render.width, s.render.height) *
                             double(out.aux.at(x, y, kAuxTerrainT));
      shadowed[i] = intersectTreesReference(terrain, hf, asset.frame, p + l * 0.05, l, 1e9).hit;
    }
  // The two populations' levels, and a threshold halfway.
  double lit = 0.0, dark = 0.0;
  int litCount = 0, darkCount = 0;
  for (size_t i = 0; i < shadowed.size(); ++i) {
    if (shadowed[i] == 0) lit += luminance[i], ++litCount;
    if (shadowed[i] == 1) dark += luminance[i], ++darkCount;
  }
  ASSERT_GT(litCount, 1000);
  ASSERT_GT(darkCount, 500) << "the reference finds long shadows";
  lit /= litCount;
  dark /= darkCount;
  EXPECT_GT(lit, 2.0 * dark);
  int judged = 0, wrong = 0;
  for (int y = 1; y + 1 < s.render.height; ++y)
    for (int x = 1; x + 1 < s.render.width; ++x) {
      const int v = shadowed[size_t(y) * s.render.width + x];
      bool uniform = v >= 0;
      for (int dy = -1; dy <= 1 && uniform; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          uniform = uniform && shadowed[size_t(y + dy) * s.render.width + x + dx] == v;
      if (!uniform) continue;
      ++judged;
      const bool darkInImage = luminance[size_t(y) * s.render.width + x] < 0.5 * (lit + dark);
      wrong += darkInImage != (v == 1);
    }
  EXPECT_GT(judged, 2000);
  EXPECT_LE(wrong, judged / 200) << wrong << " of " << judged << " ground pixels";
  EXPECT_EQ(out.stats.nanPixels, 0);
}
