// Known answers on the GPU: a flat heightmap's hit distance equals the analytic
// ray-plane distance at every pixel, for every method; a camera looking up sees only
// sky.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gl_fixture.h"
#include "render/accuracy.h"
#include "render/camera.h"
#include "sdf/sdf_scene.h"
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
  s.sky.type = SkyType::Gradient;
  s.sky.resolution = 32;
  return s;
}

// The pixel whose centre ray meets the plane y = 10 nearest world (wx, wz).
glm::ivec2 pixelNearestGround(const Scene& s, double wx, double wz) {
  const CameraBasis cam = makeCamera(s.camera);
  double best = 1e30;
  glm::ivec2 pixel(0);
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
      const glm::dvec3 p = cam.position + d * ((10.0 - cam.position.y) / d.y);
      const double dist = std::hypot(p.x - wx, p.z - wz);
      if (dist < best) best = dist, pixel = {x, y};
    }
  return pixel;
}

// The green radiance there.
double groundRadiance(const Scene& s, const RenderOutput& out, double wx, double wz) {
  const glm::ivec2 px = pixelNearestGround(s, wx, wz);
  return double(out.radiance.at(px.x, px.y, 1));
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
                         ::testing::Values(MarchMethod::Cone, MarchMethod::MaxMip,
                                           MarchMethod::Relaxed, MarchMethod::RelaxedBinary,
                                           MarchMethod::Pom, MarchMethod::Linear),
                         [](const auto& info) { return std::string(methodName(info.param)); });

TEST(Sky, CameraLookingUpSeesOnlySky) {
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.pitchDeg = 60.0;
  s.sun.direction = glm::normalize(glm::dvec3(0.0, -1.0, 0.3));  // below the horizon: no disc
  s.sky.resolution = 128;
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
        // The sky cube is stored as half floats: 11 significant bits.
        EXPECT_GE(v, std::min(a, b) * (1.0f - 1e-3f));
        EXPECT_LE(v, std::max(a, b) * (1.0f + 1e-3f));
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

TEST(WhiteFurnace, UniformWhiteSkyOnAlbedoOneGivesRadianceOne) {
  // Uniform sky of radiance 1, no sun, Lambertian-plus-specular terrain of albedo 1: the
  // diffuse (SH9) and specular (prefiltered, DFG) parts must add up to 1 everywhere.
  Scene s = flatScene(MarchMethod::Cone);
  s.sky.type = SkyType::Gradient;
  s.sky.zenith = s.sky.horizon = s.sky.ground = glm::dvec3(1.0);
  s.sky.sunDisc = false;
  s.sun.intensity = 0.0;
  s.terrain.albedo = glm::dvec3(1.0);
  // AO darkens the sky light without adding back the light that albedo-1 surfaces would
  // interreflect, which is what keeps a real furnace at exactly 1: it is off here.
  s.render.ao = false;
  s.camera.pitchDeg = -30.0;
  TerrainAsset asset = test::makeAsset(test::randomHeightfield(129, 129, 12, 5), s.terrain);
  RenderOutput out = test::renderWith(s, asset);
  ASSERT_GT(out.stats.terrainPixels, 1000);
  double worst = 0.0, sum = 0.0;
  long n = 0;
  for (int y = 0; y < out.radiance.height; ++y)
    for (int x = 0; x < out.radiance.width; ++x) {
      if (out.aux.at(x, y, 0) < 0.0f) continue;
      for (int c = 0; c < 3; ++c) {
        double v = out.radiance.at(x, y, c);
        worst = std::max(worst, std::abs(v - 1.0));
        sum += v;
        ++n;
      }
    }
  std::printf("white furnace: max abs(L - 1) = %.5f, mean L = %.5f over %ld samples\n", worst,
              sum / double(n), n);
  EXPECT_LE(worst, 0.01) << "mean " << sum / double(n);
}

TEST(SkyOrientation, GpuSeesEachFaceWhereItShouldBe) {
  // A cube with one colour per face and a white marker in the top-right quadrant of +Z.
  const glm::vec3 colours[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  SkyAsset sky;
  sky.cube.size = 16;
  for (int f = 0; f < 6; ++f) {
    Image& img = sky.cube.faces[size_t(f)];
    img = makeImage(16, 16, 3);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 3; ++c)
          img.at(x, y, c) = (f == 4 && x >= 8 && y < 8) ? 1.0f : colours[f][c];
  }
  sky.sh = projectSH9(sky.cube);
  sky.drawSunDisc = false;
  sky.hash = cubemapHash(sky.cube);
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.position = {0.0, 50000.0, 0.0};  // far above a small terrain: the view is all sky
  s.terrain.sizeMetres = {10.0, 10.0};
  s.terrain.edge = TerrainEdge::Void;  // nothing beyond the map
  s.camera.fovYDeg = 90.0;
  s.render.width = s.render.height = 64;
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(2, 2, 0.0f), s.terrain);
  struct View {
    double yaw, pitch;
    int face;
  };
  // north (-z) sees +Z, east +X, south -Z, west -X, up +Y, down (away from the terrain) -Y.
  const View views[] = {{0, 0, 4}, {90, 0, 0}, {180, 0, 5}, {270, 0, 1}, {0, 90, 2}};
  for (const View& v : views) {
    s.camera.yawDeg = v.yaw;
    s.camera.pitchDeg = v.pitch;
    RenderOutput out = test::renderWithSky(s, asset, sky);
    // Below the centre and left of it: clear of the +Z marker.
    glm::vec3 c(out.radiance.at(24, 40, 0), out.radiance.at(24, 40, 1), out.radiance.at(24, 40, 2));
    EXPECT_LT(glm::length(c - colours[v.face]), 1e-3) << "yaw " << v.yaw << " pitch " << v.pitch;
  }
  // Looking north, the marker is up and to the right on screen: not mirrored, not flipped.
  s.camera.yawDeg = 0;
  s.camera.pitchDeg = 0;
  RenderOutput north = test::renderWithSky(s, asset, sky);
  EXPECT_NEAR(north.radiance.at(48, 16, 1), 1.0f, 1e-3);  // white: green channel 1
  EXPECT_NEAR(north.radiance.at(16, 16, 1), 0.0f, 1e-3);  // top-left is +Z's magenta
  EXPECT_NEAR(north.radiance.at(48, 48, 1), 0.0f, 1e-3);  // bottom-right too
}

TEST(SdfObjects, SphereHitDistanceIsAnalyticAndItShadowsTheGround) {
  // A sphere of radius 10 resting on a flat plane at height 10, seen from the side: every
  // hit lies on it to within the shader's tolerance.
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.position = {0.0, 25.0, 60.0};
  s.camera.yawDeg = 0.0;
  s.camera.pitchDeg = -5.0;
  s.camera.fovYDeg = 40.0;
  s.sun.direction = glm::dvec3(0.0, 1.0, 0.0);  // straight overhead: the shadow is below it
  s.materials = {MaterialDesc{"white"}};
  SdfObjectDesc ball;
  ball.type = SdfType::Sphere;
  ball.radiusMetres = 10.0;
  ball.position = {0.0, 0.0, 0.0};
  ball.onGround = true;
  s.objects = {ball};
  TerrainAsset asset =
      test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);  // plane at 10 m
  placeOnGround(s, asset.heightfield, asset.frame);
  const double planeY = -50.0 + double(0.3f) * 200.0;
  ASSERT_NEAR(s.objects[0].position.y, planeY + 10.0, 1e-6);
  RenderOutput out = test::renderWith(s, asset);
  const CameraBasis cam = makeCamera(s.camera);
  const glm::dvec3 centre = s.objects[0].position;
  int hits = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
      const glm::dvec3 oc = cam.position - centre;
      const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - 100.0, disc = b * b - c;
      const float gpuT = out.aux.at(x, y, 3);
      // Rays that clear the rim by a pixel either way are not judged.
      if (disc > 4.0) {
        const double t = -b - std::sqrt(disc);
        ASSERT_GE(gpuT, 0.0f) << x << "," << y;
        // The march stops where the distance falls below the shader's tolerance, a fifth
        // of the pixel footprint: the hit point lies within it of the sphere, never past
        // the true hit. (Along a grazing ray that can be far short of it in t.)
        const double tol = 1e-4 + 0.4 * double(gpuT) * cam.tanHalfFovY / s.render.height;
        const glm::dvec3 p = cam.position + d * double(gpuT);
        EXPECT_LE(std::abs(glm::length(p - centre) - 10.0), 1.01 * tol) << x << "," << y;
        EXPECT_LE(double(gpuT), t * (1.0 + 1e-5)) << x << "," << y;
        ++hits;
      } else if (disc < -4.0) {
        EXPECT_LT(gpuT, 0.0f) << x << "," << y;
      }
    }
  EXPECT_GT(hits, 300);
  EXPECT_EQ(out.stats.nanPixels, 0);
}

TEST(SdfObjects, ASpheresSoftShadowLiesWhereItsGeometryPutsIt) {
  // A sphere of radius 0.6 resting on flat ground under a sun from (0.5, 0.7, 0.4) at the
  // default softness, seen from straight above (the case that a penumbra estimate fed a
  // distance bound cut into sharp fragments). Against the same view without the sphere:
  // where the ray to the sun passes well inside it, the sun is gone; where it clears the
  // sphere by more than the penumbra's reach (t / k at closest approach), nothing changed.
  Scene s = flatScene(MarchMethod::Cone);
  s.render.width = 128;
  s.render.height = 128;
  s.render.ao = false;
  s.terrain.albedo = glm::dvec3(0.5);
  s.camera.position = {-0.3, 14.0, -0.3};
  s.camera.yawDeg = 0.0;
  s.camera.pitchDeg = -90.0;
  s.camera.fovYDeg = 30.0;
  s.sun.direction = glm::normalize(glm::dvec3(0.5, 0.7, 0.4));
  s.materials = {MaterialDesc{"red"}};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  const RenderOutput bare = test::renderWith(s, asset);
  SdfObjectDesc ball;
  ball.type = SdfType::Sphere;
  ball.radiusMetres = 0.6;
  ball.onGround = true;
  s.objects = {ball};
  placeOnGround(s, asset.heightfield, asset.frame);
  const RenderOutput shadowed = test::renderWith(s, asset);
  const CameraBasis cam = makeCamera(s.camera);
  const glm::dvec3 centre = s.objects[0].position, l = s.sun.direction;
  const double k = 1.0 / std::tan(glm::radians(s.sun.shadowAngularRadiusDeg));
  int umbra = 0, lit = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const float t = shadowed.aux.at(x, y, 0);
      if (t < 0.0f || shadowed.aux.at(x, y, 3) >= 0.0f) continue;  // the sphere itself
      const glm::dvec3 q =
          cam.position +
          primaryRayDirection(cam, x, y, s.render.width, s.render.height) * double(t);
      const double tc = glm::dot(centre - q, l);  // closest approach along the sun ray
      if (tc <= 0.0) continue;
      const double clearance = glm::length(centre - q - l * tc) - ball.radiusMetres;
      const float before = bare.radiance.at(x, y, 1), after = shadowed.radiance.at(x, y, 1);
      if (clearance < -0.2 * ball.radiusMetres) {
        EXPECT_LT(after, 0.6f * before) << "lit in the umbra at " << x << "," << y;
        ++umbra;
      } else if (k * clearance / tc > 1.5) {
        EXPECT_NEAR(after, before, 0.01f * before)
            << "shadow where the sun is clear at " << x << "," << y;
        ++lit;
      }
    }
  EXPECT_GT(umbra, 100);
  EXPECT_GT(lit, 5000);
}

TEST(SdfObjects, ObjectsShadowTheTerrain) {
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.position = {0.0, 80.0, 0.0};
  s.camera.pitchDeg = -90.0;
  s.camera.fovYDeg = 60.0;
  s.sun.direction = glm::dvec3(0.0, 1.0, 0.0);
  s.materials = {MaterialDesc{"white"}};
  SdfObjectDesc box;
  box.type = SdfType::Box;
  box.size = {10.0, 2.0, 10.0};
  box.position = {20.0, 30.0, 0.0};  // floating: its shadow falls straight below it
  s.objects = {box};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  RenderOutput out = test::renderWith(s, asset);
  // Camera looks straight down (yaw 0: screen up is north, right is east). The box hides
  // part of its own shadow; compare the shadowed ground just beside it with open ground.
  // Radiance of the ground pixel nearest world (wx, wz), or -1 where an object covers it.
  auto groundAt = [&](double wx, double wz) {
    const glm::ivec2 px = pixelNearestGround(s, wx, wz);
    return out.aux.at(px.x, px.y, 3) < 0.0f ? double(out.radiance.at(px.x, px.y, 1)) : -1.0;
  };
  // The camera is above the box's centre line in x = 0, so the ground under the box's
  // near edge is seen past its west side (the ray clears it by 0.8 m, beyond the hit
  // tolerance of a fifth of a 1.3 m pixel); sample just inside the footprint's south edge.
  const double shadowed = groundAt(19.5, 4.0), open = groundAt(-20.0, 0.0);
  ASSERT_GE(open, 0.0);
  ASSERT_GE(shadowed, 0.0) << "the sample point must see the ground";
  std::printf("ground radiance: shadowed %.4f, open %.4f\n", shadowed, open);
  EXPECT_LT(shadowed, 0.6 * open);
}

TEST(SdfObjects, NoHolesNoFalseHitsAgainstTheCpuReference) {
  // Primitives, a CSG group, repeated objects and two fractals on flat ground, against
  // the fixed-step double reference of terramarch accuracy.
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.position = {0.0, 19.0, 24.0};
  s.camera.pitchDeg = -22.0;
  s.camera.yawDeg = 0.0;
  s.camera.fovYDeg = 50.0;
  s.render.width = 160;
  s.render.height = 96;
  s.materials = {MaterialDesc{"white"}};
  auto add = [&](SdfType type, glm::dvec3 p, SdfOp op = SdfOp::Union) -> SdfObjectDesc& {
    SdfObjectDesc o;
    o.type = type;
    o.position = p;
    o.op = op;
    o.onGround = op == SdfOp::Union;
    s.objects.push_back(o);
    return s.objects.back();
  };
  add(SdfType::Sphere, {-12.0, 0.0, 0.0}).radiusMetres = 3.0;
  add(SdfType::Box, {-5.0, 0.0, 2.0}).size = {4.0, 4.0, 4.0};
  add(SdfType::Sphere, {-5.0, 0.0, 2.0}, SdfOp::Subtract).radiusMetres = 2.6;
  SdfObjectDesc& torus = add(SdfType::Torus, {2.0, 0.0, -2.0});
  torus.radiusMetres = 2.5, torus.tubeMetres = 0.7, torus.rotationDeg = {0.0, 60.0, 0.0};
  add(SdfType::Menger, {9.0, 0.0, 0.0}).scale = 2.5;
  add(SdfType::Mandelbulb, {15.0, 0.0, -4.0}).scale = 2.5;
  SdfObjectDesc& columns = add(SdfType::Cylinder, {0.0, 0.0, -14.0});
  columns.radiusMetres = 0.6, columns.heightMetres = 5.0;
  columns.repeatCount = {6, 1, 1}, columns.repeatSpacingMetres = {4.0, 0.0, 0.0};
  // And one repeated along all three axes.
  SdfObjectDesc& lattice = add(SdfType::Sphere, {-14.0, 0.0, 8.0});
  lattice.radiusMetres = 0.7, lattice.repeatCount = {3, 3, 2};
  lattice.repeatSpacingMetres = {2.5, 2.5, 2.5};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  placeOnGround(s, asset.heightfield, asset.frame);
  RenderOutput out = test::renderWith(s, asset);
  const ObjectAccuracyReport r = measureObjectAccuracy(s, asset.heightfield, asset.frame, out.aux);
  std::printf(
      "objects: %ld reference hits, %ld holes, %ld false hits, %ld grazing, depth error "
      "mean %.3f px, max %.2f px\n",
      r.referenceHits, r.holes, r.falseHits, r.grazing, r.depthErrorMeanPixels,
      r.depthErrorMaxPixels);
  EXPECT_GT(r.referenceHits, 1500);  // 2183 when written: the objects are in view
  EXPECT_EQ(r.holes, 0);
  EXPECT_EQ(r.falseHits, 0);
  // Silhouette rays stop within the tolerance short of the surface, which along a grazing
  // ray is far: the mean is dominated by them.
  EXPECT_LT(r.grazing, r.referenceHits / 8);
  EXPECT_LT(r.depthErrorMeanPixels, 1.0);
}

namespace {

// Flat ground seen from above, lit by one light and nothing else: no sun, a black sky.
Scene lightOnlyScene() {
  Scene s = flatScene(MarchMethod::Cone);
  s.camera.position = {0.0, 60.0, 0.0};
  s.camera.pitchDeg = -90.0;
  s.camera.fovYDeg = 60.0;
  s.sun.intensity = 0.0;
  s.sky.intensity = 0.0;
  s.terrain.albedo = glm::dvec3(0.5);
  return s;
}

}  // namespace

TEST(Lights, PointLightFollowsTheInverseSquareLawAndItsRange) {
  Scene s = lightOnlyScene();
  LightDesc l;
  l.position = {0.0, 18.0, 0.0};  // 8 m above the ground
  l.intensity = 64.0;
  l.rangeMetres = 40.0;
  s.lights = {l};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  RenderOutput out = test::renderWith(s, asset);
  // Below the light: E = I / d^2 * window, reflected by the dielectric's base
  // albedo * (1 - specular albedo) / pi, plus its GGX lobe; at normal incidence the
  // specular albedo is small, so bound the result between the base alone and 1.1 x it.
  const double x2 = (8.0 * 8.0) / (40.0 * 40.0);
  const double window = (1.0 - x2 * x2) * (1.0 - x2 * x2);
  const double lambert = 0.5 / std::numbers::pi * 64.0 / 64.0 * window;
  const double below = groundRadiance(s, out, 0.0, 0.0);
  std::printf("below the light: %.4f (Lambert alone %.4f)\n", below, lambert);
  EXPECT_GT(below, 0.9 * lambert);
  EXPECT_LT(below, 1.1 * lambert);
  // At 45 degrees off the axis, 8 m out: 1/2 the distance squared and cos 45 -> 0.35x.
  const double side = groundRadiance(s, out, 8.0, 0.0);
  const double x2Side = 2.0 * x2;
  const double windowSide = (1.0 - x2Side * x2Side) * (1.0 - x2Side * x2Side);
  EXPECT_NEAR(side / below, 0.3536 * windowSide / window, 0.05);
  // Beyond the range (42 m out, 42.8 m away): nothing at all.
  EXPECT_EQ(groundRadiance(s, out, 42.0, 0.0), 0.0);
}

TEST(Lights, SpotLightsEndAtTheirConeAndObjectsShadowThem) {
  Scene s = lightOnlyScene();
  LightDesc l;
  l.type = LightType::Spot;
  l.position = {0.0, 30.0, 0.0};  // 20 m above the ground, pointing down
  l.intensity = 4000.0;
  l.outerAngleDeg = 20.0;
  l.innerAngleDeg = 15.0;
  l.radiusMetres = 0.0;
  s.lights = {l};
  s.materials = {MaterialDesc{"white"}};
  SdfObjectDesc ball;
  ball.radiusMetres = 1.0;
  ball.position = {-2.0, 20.0, 0.0};  // floating halfway: a hard shadow at (-4, 0)
  s.objects = {ball};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  RenderOutput out = test::renderWith(s, asset);
  const double centre = groundRadiance(s, out, 0.0, 0.0);
  const double inside = groundRadiance(s, out, 4.0, 0.0);     // 11 degrees
  const double outside = groundRadiance(s, out, 0.0, 9.0);    // 24 degrees
  const double shadowed = groundRadiance(s, out, -4.0, 0.0);  // behind the ball
  std::printf("spot: centre %.4f, 11 deg %.4f, 24 deg %.4f, shadow %.4f\n", centre, inside, outside,
              shadowed);
  EXPECT_GT(centre, 0.5);
  EXPECT_GT(inside, 0.8 * centre * std::pow(std::cos(std::atan(0.2)), 3));
  EXPECT_EQ(outside, 0.0);
  EXPECT_LT(shadowed, 0.02 * centre);
}

TEST(SdfObjects, GlassOfIndexOneIsInvisible) {
  // A floating untinted glass sphere of ior 1 bends nothing and casts no shadow: through
  // it the ground looks as it does without it (away from the rim, where Fresnel
  // reflection takes over, and but for the rare sample that reflects).
  Scene s = flatScene(MarchMethod::Cone);
  s.render.ao = false;
  // Plain ground: seen through glass it is a secondary ray, whose textures are read at
  // the finest level rather than filtered for the pixel.
  s.terrain.albedo = glm::dvec3(0.4);
  s.camera.position = {0.0, 40.0, 40.0};
  s.camera.yawDeg = 0.0;
  s.camera.pitchDeg = -45.0;
  MaterialDesc glass{"glass", MaterialType::Glass, glm::dvec3(1.0)};
  glass.ior = 1.0;
  s.materials = {glass};
  TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
  const RenderOutput without = test::renderWith(s, asset);
  SdfObjectDesc ball;
  ball.radiusMetres = 8.0;
  ball.position = {0.0, 22.0, 0.0};
  s.objects = {ball};
  const RenderOutput with = test::renderWith(s, asset);
  const CameraBasis cam = makeCamera(s.camera);
  int inside = 0, same = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, s.render.width, s.render.height);
      const glm::dvec3 oc = cam.position - ball.position;
      const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - 64.0);
      if (disc < 0.25 * 64.0) continue;  // within 30 degrees of grazing: Fresnel's
      ++inside;
      const float a = without.radiance.at(x, y, 1), c = with.radiance.at(x, y, 1);
      same += std::abs(a - c) <= 0.02f * a + 1e-4f;
    }
  std::printf("glass ior 1: %d of %d pixels through the sphere unchanged\n", same, inside);
  EXPECT_GT(inside, 200);
  EXPECT_GE(same, int(0.95 * inside));
}

TEST(SdfObjects, SunShadowSoftnessSetsThePenumbra) {
  // A floating slab 20 m above flat ground, the sun at 63 degrees: its shadow's far edge,
  // seen past it from straight above, is sharp with sun.shadow_softness 0 and a metres-wide
  // penumbra with 10 degrees.
  auto edgeWidth = [](double softnessDeg) {
    Scene s = flatScene(MarchMethod::Cone);
    s.render.width = 192;
    s.render.height = 128;
    s.render.ao = false;
    s.terrain.albedo = glm::dvec3(0.5);
    s.camera.position = {0.0, 60.0, 0.0};
    s.camera.pitchDeg = -90.0;
    s.camera.fovYDeg = 60.0;
    s.sun.direction = glm::normalize(glm::dvec3(0.5, 1.0, 0.0));
    s.sun.shadowAngularRadiusDeg = softnessDeg;
    s.materials = {MaterialDesc{"white"}};
    SdfObjectDesc slab;
    slab.type = SdfType::Box;
    slab.size = {10.0, 1.0, 10.0};
    slab.position = {0.0, 30.0, 0.0};  // its shadow: x in [-15, -5] on the ground at y = 10
    s.objects = {slab};
    TerrainAsset asset = test::makeAsset(makeFlatHeightfield(65, 53, 0.3f), s.terrain);
    const RenderOutput out = test::renderWith(s, asset);
    std::vector<double> xs, profile;
    for (double x = -24.0; x <= -9.0; x += 0.25) xs.push_back(x);
    for (double x : xs) profile.push_back(groundRadiance(s, out, x, 0.0));
    const double lit = *std::max_element(profile.begin(), profile.end());
    const double dark = *std::min_element(profile.begin(), profile.end());
    // Where the profile crosses 25% and 75% of the way from umbra to open ground.
    double at25 = 0.0, at75 = 0.0;
    for (size_t i = 0; i < xs.size(); ++i) {
      const double f = (profile[i] - dark) / std::max(lit - dark, 1e-9);
      if (f >= 0.75) at75 = xs[i];
      if (f >= 0.25) at25 = xs[i];
    }
    std::printf("softness %.0f deg: lit %.4f, umbra %.4f, 25-75%% edge width %.2f m\n", softnessDeg,
                lit, dark, at25 - at75);
    EXPECT_LT(dark, 0.5 * lit);  // the umbra keeps the sky light
    return at25 - at75;
  };
  EXPECT_LE(edgeWidth(0.0), 1.0);
  EXPECT_GE(edgeWidth(10.0), 1.5);  // 2.5 m when written
}
