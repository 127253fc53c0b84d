// The sky on the CPU: SH9 known answers, cube orientation, every input layout, the sun
// finder and the DFG table.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "core/error.h"
#include "core/tonemap.h"
#include "sky/atmosphere.h"
#include "sky/clouds.h"
#include "sky/cubemap.h"
#include "sky/dfg.h"
#include "sky/sky_asset.h"
#include "test_util.h"

using namespace terra;

namespace {

Cubemap fromFunction(int size, const std::function<glm::dvec3(const glm::dvec3&)>& f) {
  Cubemap c;
  c.size = size;
  for (int face = 0; face < 6; ++face) {
    Image& img = c.faces[size_t(face)];
    img = makeImage(size, size, 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        glm::dvec3 d =
            glm::normalize(worldFromCube(cubeDirection(face, (x + 0.5) / size, (y + 0.5) / size)));
        glm::dvec3 v = f(d);
        for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = float(v[ch]);
      }
  }
  return c;
}

// Six flat colours, one per face, and a white marker in the top-right quadrant of +Z.
const glm::vec3 kFaceColour[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
Cubemap colouredCube(int size) {
  Cubemap c;
  c.size = size;
  for (int face = 0; face < 6; ++face) {
    Image& img = c.faces[size_t(face)];
    img = makeImage(size, size, 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        glm::vec3 col = kFaceColour[face];
        if (face == 4 && x >= size / 2 && y < size / 2) col = {1, 1, 1};
        for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = col[ch];
      }
  }
  return c;
}

void expectSameCube(const Cubemap& a, const Cubemap& b, float tol) {
  ASSERT_EQ(a.size, b.size);
  for (int f = 0; f < 6; ++f)
    for (size_t i = 0; i < a.faces[size_t(f)].pixels.size(); ++i)
      ASSERT_NEAR(a.faces[size_t(f)].pixels[i], b.faces[size_t(f)].pixels[i], tol) << "face " << f;
}

}  // namespace

TEST(SH9, ConstantSkyHasItsKnownValue) {
  Cubemap c = fromFunction(16, [](const glm::dvec3&) { return glm::dvec3(0.7, 1.0, 2.5); });
  SH9 sh = projectSH9(c);
  // L00 = L * integral of Y00 = L * 0.2820948 * 4 pi; every other coefficient vanishes.
  EXPECT_NEAR(sh.c[0].x, 0.7 * 0.28209479 * 4 * M_PI, 1e-6);
  for (int i = 1; i < 9; ++i) EXPECT_NEAR(glm::length(sh.c[size_t(i)]), 0.0, 1e-9) << i;
  for (glm::dvec3 n :
       {glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), glm::normalize(glm::dvec3(-1, -2, 3))}) {
    glm::dvec3 e = shIrradianceOverPi(sh, n);
    EXPECT_NEAR(e.x, 0.7, 1e-6);
    EXPECT_NEAR(e.z, 2.5, 1e-6);
  }
}

TEST(SH9, LinearSkyIrradianceIsExact) {
  // L(d) = 1 + a.d: the clamped-cosine convolution gives E/pi = 1 + (2/3) a.n exactly.
  const glm::dvec3 a(0.3, -0.5, 0.2);
  Cubemap c =
      fromFunction(32, [&](const glm::dvec3& d) { return glm::dvec3(1.0 + glm::dot(a, d)); });
  SH9 sh = projectSH9(c);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  for (int i = 0; i < 50; ++i) {
    glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    EXPECT_NEAR(shIrradianceOverPi(sh, n).x, 1.0 + 2.0 / 3.0 * glm::dot(a, n), 2e-4);
  }
}

TEST(Cubemap, TexelSolidAnglesCoverTheSphere) {
  double sum = 0;
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 7; ++x) sum += texelSolidAngle(x, y, 7);
  EXPECT_NEAR(sum * 6, 4 * M_PI, 1e-9);
}

TEST(Cubemap, OrientationEachFaceWhereItShouldBe) {
  Cubemap c = colouredCube(8);
  // World directions and the face each must see: east +X, west -X, up +Y, down -Y,
  // north (world -z) +Z, south -Z.
  const glm::dvec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int f = 0; f < 6; ++f) {
    glm::dvec3 d = dirs[f] + glm::dvec3(0.01, -0.02, 0.015);  // off-centre, away from the marker
    if (f == 4) d = dirs[f] + glm::dvec3(-0.2, -0.2, 0.0);
    EXPECT_EQ(sampleCubemap(c, glm::normalize(d)), kFaceColour[f]) << "face " << f;
  }
  // Not mirrored: looking north, the marker (top-right of the +Z image) is up and to the
  // right, i.e. towards east (+x) and up.
  EXPECT_EQ(sampleCubemap(c, glm::normalize(glm::dvec3(0.5, 0.5, -1.0))), glm::vec3(1, 1, 1));
  EXPECT_NE(sampleCubemap(c, glm::normalize(glm::dvec3(-0.5, 0.5, -1.0))), glm::vec3(1, 1, 1));
  EXPECT_NE(sampleCubemap(c, glm::normalize(glm::dvec3(0.5, -0.5, -1.0))), glm::vec3(1, 1, 1));
}

TEST(Cubemap, AllLayoutsGiveTheSameCube) {
  test::TempDir dir;
  const int s = 8;
  Cubemap ref = colouredCube(s);
  // Add a gradient so that rotations and flips would show.
  for (auto& f : ref.faces)
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) f.at(x, y, 1) = float(x + s * y) / float(s * s);
  auto encode = [](Image img) {
    for (float& v : img.pixels) v = srgbEncode(v);
    return img;
  };
  // Six files with the learnopengl names.
  const char* names[6] = {"right", "left", "top", "bottom", "front", "back"};
  std::filesystem::create_directories(dir.path() / "faces");
  for (int f = 0; f < 6; ++f)
    writeExr(dir.file(std::string("faces/") + names[f] + ".exr"), ref.faces[size_t(f)], {});
  expectSameCube(loadCubemap(dir.file("faces")), ref, 1e-6f);
  // 8-bit PNG faces are sRGB: linearised on load, to 8-bit precision.
  std::filesystem::create_directories(dir.path() / "png");
  const char* pnames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (int f = 0; f < 6; ++f)
    writePng8(dir.file(std::string("png/") + pnames[f] + ".png"), encode(ref.faces[size_t(f)]));
  expectSameCube(loadCubemap(dir.file("png")), ref, 0.01f);

  auto canvas = [&](int w, int h) {
    Image img = makeImage(w * s, h * s, 3);
    return img;
  };
  auto paste = [&](Image& dst, const Image& face, int cx, int cy, bool rot) {
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x)
        for (int ch = 0; ch < 3; ++ch)
          dst.at(cx * s + x, cy * s + y, ch) =
              rot ? face.at(s - 1 - x, s - 1 - y, ch) : face.at(x, y, ch);
  };
  Image hcross = canvas(4, 3);
  paste(hcross, ref.faces[2], 1, 0, false);
  paste(hcross, ref.faces[1], 0, 1, false);
  paste(hcross, ref.faces[4], 1, 1, false);
  paste(hcross, ref.faces[0], 2, 1, false);
  paste(hcross, ref.faces[5], 3, 1, false);
  paste(hcross, ref.faces[3], 1, 2, false);
  writeExr(dir.file("hcross.exr"), hcross, {});
  expectSameCube(loadCubemap(dir.file("hcross.exr")), ref, 1e-6f);

  Image vcross = canvas(3, 4);
  paste(vcross, ref.faces[2], 1, 0, false);
  paste(vcross, ref.faces[1], 0, 1, false);
  paste(vcross, ref.faces[4], 1, 1, false);
  paste(vcross, ref.faces[0], 2, 1, false);
  paste(vcross, ref.faces[3], 1, 2, false);
  paste(vcross, ref.faces[5], 1, 3, true);
  writeExr(dir.file("vcross.exr"), vcross, {});
  expectSameCube(loadCubemap(dir.file("vcross.exr")), ref, 1e-6f);

  Image strip = canvas(1, 6);
  for (int f = 0; f < 6; ++f) paste(strip, ref.faces[size_t(f)], 0, f, false);
  writeExr(dir.file("strip.exr"), strip, {});
  expectSameCube(loadCubemap(dir.file("strip.exr")), ref, 1e-6f);
}

TEST(Cubemap, DdsCubeLoadsWithEachFaceInPlace) {
  // An uncompressed BGRA8 DDS cube (DDSCAPS2_CUBEMAP with all six faces): OpenImageIO
  // presents it as a 1:6 strip in +X -X +Y -Y +Z -Z order.
  test::TempDir dir;
  const uint32_t S = 8;
  std::vector<unsigned char> file(128, 0);
  auto put = [&](size_t off, uint32_t v) {
    for (int i = 0; i < 4; ++i) file[off + size_t(i)] = (unsigned char)(v >> (8 * i));
  };
  file[0] = 'D', file[1] = 'D', file[2] = 'S', file[3] = ' ';
  put(4, 124);
  put(8, 0x1 | 0x2 | 0x4 | 0x8 | 0x1000);  // caps, height, width, pitch, pixel format
  put(12, S);
  put(16, S);
  put(20, S * 4);
  put(28, 1);
  put(76, 32);
  put(80, 0x41);  // RGB | alpha
  put(88, 32);
  put(92, 0x00ff0000);
  put(96, 0x0000ff00);
  put(100, 0x000000ff);
  put(104, 0xff000000);
  put(108, 0x1000 | 0x8);    // texture | complex
  put(112, 0x200 | 0xfc00);  // cubemap, all six faces
  for (int f = 0; f < 6; ++f)
    for (uint32_t i = 0; i < S * S; ++i) {
      file.push_back((unsigned char)(kFaceColour[f].z * 255));
      file.push_back((unsigned char)(kFaceColour[f].y * 255));
      file.push_back((unsigned char)(kFaceColour[f].x * 255));
      file.push_back(255);
    }
  std::ofstream(dir.file("cube.dds"), std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
  Cubemap c = loadCubemap(dir.file("cube.dds"));
  ASSERT_EQ(c.size, int(S));
  for (int f = 0; f < 6; ++f) EXPECT_EQ(c.texel(f, 3, 3), kFaceColour[f]) << "face " << f;
}

TEST(Cubemap, EquirectConvertsToTheSameDirections) {
  // Panorama of colour = direction; after conversion the cube must return each
  // direction's own value.
  const int w = 512, h = 256;
  Image eq = makeImage(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double u = (x + 0.5) / w, v = (y + 0.5) / h;
      double phi = (u - 0.5) * 2 * M_PI, theta = v * M_PI;
      glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                   -std::sin(theta) * std::cos(phi));
      for (int ch = 0; ch < 3; ++ch) eq.at(x, y, ch) = float(d[ch]);
    }
  // The centre column is north (-z), the top row up.
  EXPECT_NEAR(eq.at(w / 2, h / 2, 2), -1.0f, 1e-3f);
  Cubemap c = cubemapFromEquirect(eq, 32);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    if (std::abs(d.y) > 0.95) continue;  // the poles squeeze a whole row into a point
    glm::vec3 v = sampleCubemap(c, d);
    EXPECT_NEAR(glm::length(glm::dvec3(v) - d), 0.0, 0.03) << d.x << " " << d.y << " " << d.z;
  }
}

TEST(Cubemap, WrittenLayoutsReadBackToTheSameCube) {
  // terramarch sky's layouts: a cube written as a cross, a strip and a folder of faces
  // reads back texel for texel (values a half float holds exactly); as a panorama it
  // reads back as the same directions, within the two resamplings' blur.
  test::TempDir dir;
  Cubemap cube = colouredCube(16);
  writeSkyImage(cubemapToCross(cube), dir.file("cross.exr"));
  writeSkyImage(cubemapToStrip(cube), dir.file("strip.exr"));
  writeCubemapFaces(cube, dir.file("faces"), "exr");
  expectSameCube(loadCubemap(dir.file("cross.exr")), cube, 0.0f);
  expectSameCube(loadCubemap(dir.file("strip.exr")), cube, 0.0f);
  expectSameCube(loadCubemap(dir.file("faces")), cube, 0.0f);
  const Image cross = cubemapToCross(cube);
  EXPECT_EQ(cross.width, 64);
  EXPECT_EQ(cross.height, 48);
  // Colour = 0.5 + 0.5 direction (sky radiance is not negative), as a 2:1 panorama and
  // back.
  const Cubemap directions = fromFunction(32, [](const glm::dvec3& d) { return 0.5 + 0.5 * d; });
  const Image eq = cubemapToEquirect(directions, 256);
  ASSERT_EQ(eq.width, 256);
  ASSERT_EQ(eq.height, 128);
  EXPECT_NEAR(eq.at(128, 64, 2), 0.0f, 0.01f) << "the centre column looks north";
  EXPECT_NEAR(eq.at(192, 64, 0), 1.0f, 0.01f) << "three quarters across looks east";
  EXPECT_NEAR(eq.at(10, 0, 1), 1.0f, 0.01f) << "the top row looks up";
  writeSkyImage(eq, dir.file("eq.exr"));
  const Cubemap back = loadCubemap(dir.file("eq.exr"));
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    if (std::abs(d.y) > 0.95) continue;  // the poles squeeze a whole row into a point
    EXPECT_NEAR(glm::length(glm::dvec3(sampleCubemap(back, d)) - (0.5 + 0.5 * d)), 0.0, 0.015);
  }
}

TEST(Cubemap, BadInputsNameTheFile) {
  test::TempDir dir;
  EXPECT_THROW(loadCubemap(dir.file("none")), InputError);
  std::filesystem::create_directories(dir.path() / "partial");
  Image face = makeImage(4, 4, 3, 0.5f);
  writeExr(dir.file("partial/px.exr"), face, {});
  try {
    loadCubemap(dir.file("partial"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nx/left"), std::string::npos) << e.what();
  }
  Image odd = face;
  odd.width = 5;
  odd.height = 3;
  odd.pixels.assign(45, 0.5f);
  writeExr(dir.file("odd.exr"), odd, {});
  EXPECT_THROW(loadCubemap(dir.file("odd.exr")), InputError);
}

TEST(Cubemap, SunFinderRecoversABrightSpot) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.4, 0.35, -0.7));
  Cubemap c = fromFunction(64, [&](const glm::dvec3& d) {
    double cosang = glm::dot(d, sun);
    return glm::dvec3(0.2 + (cosang > 0.9995 ? 500.0 : 0.0) + 0.3 * std::max(d.y, 0.0));
  });
  glm::dvec3 found = findSunDirection(c);
  EXPECT_GT(glm::dot(found, sun), std::cos(glm::radians(1.0)));
}

TEST(Cubemap, TheSmoothedCubeKeepsAConstantSkyAndASmoothOneAndSoftensSteps) {
  // A constant sky comes back as it was.
  const Cubemap grey = makeGradientSky(glm::dvec3(0.3), glm::dvec3(0.3), glm::dvec3(0.3), 16);
  const Cubemap greyUp = upsampleCubemapSmooth(grey, 2);
  ASSERT_EQ(greyUp.size, 32);
  for (const Image& f : greyUp.faces)
    for (float v : f.pixels) EXPECT_NEAR(v, 0.3f, 1e-6f);
  // A smooth sky is the same along every direction, the faces' edges and corners
  // included (an edge joined wrongly would be off by the sky's whole range there).
  const Cubemap sky = makeGradientSky(glm::dvec3(0.1, 0.2, 0.9), glm::dvec3(0.8, 0.7, 0.5),
                                      glm::dvec3(0.2, 0.15, 0.1), 64);
  const Cubemap up = upsampleCubemapSmooth(sky, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const glm::vec3 a = sampleCubemap(sky, d), b = sampleCubemap(up, d);
    worst = std::max({worst, double(std::abs(a.x - b.x)), double(std::abs(a.y - b.y)),
                      double(std::abs(a.z - b.z))});
  }
  EXPECT_LT(worst, 0.02);  // of a range of 0.8
  // A checker of 4-texel squares, 0 and 1: the B-spline is a weighted mean, so nothing
  // overshoots; the face's mean is kept, and no step between neighbours is left whole.
  Cubemap checker = makeGradientSky(glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0), 16);
  for (Image& f : checker.faces)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 3; ++c) f.at(x, y, c) = float((x / 4 + y / 4) % 2);
  const Cubemap soft = upsampleCubemapSmooth(checker, 2);
  for (const Image& f : soft.faces) {
    double sum = 0.0, steepest = 0.0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        const float v = f.at(x, y, 0);
        EXPECT_GE(v, -1e-6f);
        EXPECT_LE(v, 1.0f + 1e-6f);
        sum += v;
        if (x + 1 < 32) steepest = std::max(steepest, double(std::abs(f.at(x + 1, y, 0) - v)));
        if (y + 1 < 32) steepest = std::max(steepest, double(std::abs(f.at(x, y + 1, 0) - v)));
      }
    EXPECT_NEAR(sum / (32 * 32), 0.5, 0.02);
    EXPECT_LT(steepest, 0.5);
  }
}

TEST(Dfg, TableIsEnergyBoundedAndSmoothAtTheCorners) {
  const int n = 16;
  auto lut = computeDfgLut(n, 512);
  for (const auto& v : lut) {
    EXPECT_GE(v.x, 0.0f);
    EXPECT_GE(v.y, 0.0f);
    EXPECT_LE(v.x + v.y, 1.0f + 1e-3f);
  }
  // Smooth surfaces seen head-on reflect everything the Fresnel term allows: A + B ~ 1.
  glm::vec2 smoothHeadOn = lut[size_t(0) * n + (n - 1)];
  EXPECT_NEAR(smoothHeadOn.x + smoothHeadOn.y, 1.0f, 0.03f);
}

TEST(Atmosphere, SunTransmittanceAtTheZenithIsTheClosedFormAndRedAtSunset) {
  // Straight up from 1 m, the optical depth of an exponential layer of scale height H
  // up to the top Ra - Re is H (exp(-1/H) - exp(-(Ra - Re)/H)).
  using namespace atmosphere;
  const double top = kTopRadiusMetres - kPlanetRadiusMetres, turbidity = 2.0;
  auto depth = [&](double h) { return h * (std::exp(-1.0 / h) - std::exp(-top / h)); };
  const glm::dvec3 zenith = sunTransmittance({0.0, 1.0, 0.0}, turbidity);
  for (int c = 0; c < 3; ++c) {
    const double tau = kRayleighScattering[c] * depth(kRayleighScaleHeightMetres) +
                       kMieScatteringPerTurbidity * turbidity * kMieExtinctionPerScattering *
                           depth(kMieScaleHeightMetres);
    EXPECT_NEAR(zenith[c], std::exp(-tau), 1e-3 * std::exp(-tau)) << "channel " << c;
  }
  // Low suns pass through more air, blue the most; below the horizon the planet hides it.
  const glm::dvec3 sunset = sunTransmittance({std::cos(0.02), std::sin(0.02), 0.0}, turbidity);
  EXPECT_LT(sunset.z, zenith.z);
  EXPECT_GT(sunset.x / sunset.z, 5.0);
  EXPECT_EQ(sunTransmittance({1.0, -0.1, 0.0}, turbidity), glm::dvec3(0.0));
}

// The cloud layer (sky/clouds.h), rendered into the procedural sky's cube.
namespace {

ProceduralSkyParams cloudySky(double coverage) {
  ProceduralSkyParams p;
  p.sunDirection = glm::normalize(glm::dvec3(0.4, 0.5, -0.6));
  p.size = 24;
  p.clouds.coverage = coverage;
  return p;
}

// The fraction of directions at least 20 degrees up whose view the layer mostly blocks.
double coveredFraction(const CloudsDesc& clouds) {
  CloudLighting light;
  int covered = 0, total = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double azimuth = 2.0 * M_PI * (i + 0.5) / 40.0;
      const double up =
          std::sin(glm::radians(20.0)) + (1.0 - std::sin(glm::radians(20.0))) * (j + 0.5) / 40.0;
      const double r = std::sqrt(1.0 - up * up);
      const glm::dvec3 d(r * std::cos(azimuth), up, r * std::sin(azimuth));
      covered += traceClouds(clouds, light, d, 0.5, 0.0).transmittance < 0.5;
      ++total;
    }
  return double(covered) / total;
}

}  // namespace

TEST(Clouds, NoCoverageIsTheClearSkyBitForBit) {
  const Cubemap clear = makeProceduralSky(cloudySky(0.0));
  ProceduralSkyParams none = cloudySky(0.6);
  none.clouds.density = 0.0;  // a layer that does not scatter is no layer either
  const Cubemap noLayer = makeProceduralSky(none);
  for (int f = 0; f < 6; ++f)
    EXPECT_EQ(noLayer.faces[size_t(f)].pixels, clear.faces[size_t(f)].pixels);
  // Clouds change the sky above the horizon and nothing below it (the eye is under them).
  const Cubemap cloudy = makeProceduralSky(cloudySky(0.6));
  int changedAbove = 0, changedBelow = 0;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < clear.size; ++y)
      for (int x = 0; x < clear.size; ++x) {
        const glm::dvec3 d =
            worldFromCube(cubeDirection(f, (x + 0.5) / clear.size, (y + 0.5) / clear.size));
        const bool changed = cloudy.texel(f, x, y) != clear.texel(f, x, y);
        (d.y > 0.0 ? changedAbove : changedBelow) += changed;
        for (int ch = 0; ch < 3; ++ch) ASSERT_TRUE(std::isfinite(cloudy.texel(f, x, y)[ch]));
      }
  EXPECT_GT(changedAbove, clear.size * clear.size);
  EXPECT_EQ(changedBelow, 0);
}

TEST(Clouds, CoverageIsTheFractionOfTheSkyCovered) {
  // Measured over the sky above 20 degrees, within 0.15 of the key, and never falling.
  CloudsDesc clouds;
  double previous = -1.0;
  for (double coverage : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) {
    clouds.coverage = coverage;
    const double covered = coveredFraction(clouds);
    std::printf("coverage %.1f: %.3f of the sky above 20 degrees covered\n", coverage, covered);
    EXPECT_NEAR(covered, coverage, 0.15) << "coverage " << coverage;
    EXPECT_GE(covered, previous);
    previous = covered;
  }
}

TEST(Clouds, WindShiftsThePatternAndNothingElse) {
  CloudsDesc still, windy;
  still.coverage = windy.coverage = 0.5;
  windy.windOffsetMetres = {1234.5, -678.0};
  int inside = 0;
  for (int i = 0; i < 400; ++i) {
    const double x = 97.0 * i - 20000.0, z = 31.0 * i - 5000.0, h = 1600.0 + 2.0 * i;
    const double a = cloudExtinctionPerMetre(windy, x, z, h);
    EXPECT_NEAR(a, cloudExtinctionPerMetre(still, x + 1234.5, z - 678.0, h), 1e-9);
    inside += a > 0.0;
  }
  EXPECT_GT(inside, 40);  // the samples do meet clouds
  EXPECT_EQ(cloudExtinctionPerMetre(still, 0.0, 0.0, still.altitudeMetres - 1.0), 0.0);
  EXPECT_EQ(
      cloudExtinctionPerMetre(still, 0.0, 0.0, still.altitudeMetres + still.thicknessMetres + 1.0),
      0.0);
}

TEST(Clouds, TheShadowMapIsTheLayersTransmittanceTowardsTheSun) {
  // 80 m texels resolve every octave of 3000 m clouds. The reference integrates the
  // layer's extinction along each texel's ray to the sun, 400 steps through the layer,
  // at points turned into the sky's frame by worldFromSkyFrame's inverse. The map's
  // jittered 8 to 32 steps are unbiased but noisy at a cloud's sharp edge, texel by texel:
  // checked over blocks of 4x4 texels and on average.
  CloudsDesc clouds;
  clouds.coverage = 0.6;
  const double side = 2560.0;
  const int texels = 32;
  const glm::dvec2 centre{1000.0, -3000.0};
  long shaded = 0, clear = 0;
  double errorSum = 0.0, meanGot = 0.0, meanExpected = 0.0, worst = 0.0;
  struct Sun {
    glm::dvec3 toSun;
    double rotationDeg;
  };
  for (const Sun& sun :
       {Sun{{0.0, 1.0, 0.0}, 0.0}, Sun{glm::normalize(glm::dvec3(0.5, 0.6, -0.3)), 35.0},
        Sun{glm::normalize(glm::dvec3(-0.9, 0.05, 0.2)), -80.0}}) {
    const CloudShadowMap map =
        bakeCloudShadowMap(clouds, sun.toSun, sun.rotationDeg, centre, side, texels);
    ASSERT_EQ(map.transmittance.size(), size_t(texels * texels));
    std::vector<double> blockGot(texels * texels / 16, 0.0), blockExpected(blockGot);
    Scene unturn;
    unturn.sky.rotationDeg = -sun.rotationDeg;
    const double sine = std::max(sun.toSun.y, kCloudShadowMinSunSine);
    const int steps = 400;
    for (int row = 0; row < texels; ++row)
      for (int col = 0; col < texels; ++col) {
        const glm::dvec2 base =
            centre - 0.5 * side + (glm::dvec2(col, row) + 0.5) * (side / texels);
        double depth = 0.0;
        for (int k = 0; k < steps; ++k) {
          const double up = (k + 0.5) * clouds.thicknessMetres / steps;
          const glm::dvec2 w = base + glm::dvec2(sun.toSun.x, sun.toSun.z) / sine * up;
          const glm::dvec3 sky = worldFromSkyFrame(unturn, glm::dvec3(w.x, 0.0, w.y));
          depth += cloudExtinctionPerMetre(clouds, sky.x, sky.z, clouds.altitudeMetres + up) *
                   clouds.thicknessMetres / steps / sine;
        }
        const double expected = std::exp(-depth);
        const float got = map.transmittance[size_t(row) * texels + col];
        blockGot[(row / 4) * (texels / 4) + col / 4] += got / 16.0;
        blockExpected[(row / 4) * (texels / 4) + col / 4] += expected / 16.0;
        errorSum += std::abs(got - expected);
        worst = std::max(worst, std::abs(got - expected));
        meanGot += got;
        meanExpected += expected;
        shaded += expected < 0.5;
        clear += expected > 0.99;
      }
    // Over blocks of 4x4 texels (320 m), as the shader's filtering sees it.
    for (size_t b = 0; b < blockGot.size(); ++b)
      EXPECT_NEAR(blockGot[b], blockExpected[b], 0.1) << "block " << b;
  }
  const double n = 3.0 * texels * texels;
  std::printf(
      "shadow map: mean |error| %.4f, worst %.3f, mean transmittance %.4f (reference %.4f)\n",
      errorSum / n, worst, meanGot / n, meanExpected / n);
  EXPECT_LT(errorSum / n, 0.02);
  EXPECT_NEAR(meanGot / n, meanExpected / n, 0.01);
  EXPECT_GT(shaded, 100) << "the square holds no cloud: the case tests nothing";
  EXPECT_GT(clear, 100);
  clouds.coverage = 0.0;
  for (float t : bakeCloudShadowMap(clouds, {0.0, 1.0, 0.0}, 0.0, centre, side, 8).transmittance)
    EXPECT_EQ(t, 1.0f);
}

TEST(Clouds, TheImageBasedLightSeesThemAndTheSunsDiscHidesBehindThem) {
  // An overcast sky lights the ground with whiter, dimmer light than the clear blue one.
  const SH9 clear = projectSH9(makeProceduralSky(cloudySky(0.0)));
  ProceduralSkyParams overcast = cloudySky(1.0);
  overcast.clouds.density = 4.0;
  const SH9 grey = projectSH9(makeProceduralSky(overcast));
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const glm::dvec3 e0 = shIrradianceOverPi(clear, up), e1 = shIrradianceOverPi(grey, up);
  EXPECT_LT(e1.z / e1.x, 0.8 * (e0.z / e0.x))
      << "blue/red " << e1.z / e1.x << " vs " << e0.z / e0.x;
  // The disc is the shader's, drawn over the cube: the clouds in front of it dim it.
  const auto sky = [](const std::string& clouds) {
    return loadSkyAsset(
        parseScene(R"({"sun": {"direction": [0.2, 0.9, 0.1]}, "sky": {"clouds": )" + clouds + "}}",
                   "clouds.json", "."));
  };
  EXPECT_EQ(sky(R"({"coverage": 0})").sunDiscVisibility, 1.0);
  EXPECT_LT(sky(R"({"coverage": 1, "density": 4})").sunDiscVisibility, 0.01);
  // The layer is the procedural sky's: a gradient sky with clouds is refused by key.
  EXPECT_THROW(parseScene(R"({"sky": {"type": "gradient", "clouds": {"coverage": 0.5}}})",
                          "clouds.json", "."),
               InputError);
}

// The sun of an image sky (estimateSun, removeSun): known answers on made-up cubes.
namespace {

// A uniform grey sky with a sun of excess radiance `sun` in the texels within 1 degree
// of direction d; returns the excess irradiance it adds (the sum over those texels).
glm::dvec3 paintSun(Cubemap& cube, const glm::dvec3& d, const glm::dvec3& sky,
                    const glm::dvec3& sun, double clipAt = 1e30) {
  glm::dvec3 irradiance(0.0);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < cube.size; ++y)
      for (int x = 0; x < cube.size; ++x) {
        const glm::dvec3 dir = glm::normalize(
            worldFromCube(cubeDirection(f, (x + 0.5) / cube.size, (y + 0.5) / cube.size)));
        glm::dvec3 c = sky;
        if (glm::dot(dir, d) >= std::cos(glm::radians(1.0))) {
          c = glm::min(sky + sun, glm::dvec3(clipAt));
          irradiance += (c - sky) * texelSolidAngle(x, y, cube.size);
        }
        for (int ch = 0; ch < 3; ++ch) cube.faces[size_t(f)].at(x, y, ch) = float(c[ch]);
      }
  return irradiance;
}

}  // namespace

TEST(SunEstimate, AnHdrSunIsMeasuredAndRemovedFromTheSky) {
  Cubemap cube = makeGradientSky(glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0), 128);
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.6, -0.5)), sky(0.4, 0.5, 0.6);
  const glm::dvec3 excess = paintSun(cube, d, sky, glm::dvec3(2000.0, 1800.0, 1500.0));
  const SunEstimate e = estimateSun(cube, d, projectSH9(cube));
  EXPECT_TRUE(e.measured);
  const double expected = 0.2126 * excess.x + 0.7152 * excess.y + 0.0722 * excess.z;
  EXPECT_NEAR(e.irradiance, expected, 1e-6 * expected);
  EXPECT_NEAR(e.colour.x / e.colour.z, 2000.0 / 1500.0, 1e-6);
  // Without its sun the sky is the uniform grey again, and so is its light.
  removeSun(cube, d, e);
  for (int f = 0; f < 6; ++f)
    for (float v : cube.faces[size_t(f)].pixels) ASSERT_LE(v, 0.6f + 1e-6f);
  const glm::dvec3 e0 = shIrradianceOverPi(projectSH9(cube), {0.0, 1.0, 0.0});
  EXPECT_NEAR(e0.y, 0.5, 1e-3);
}

TEST(SunEstimate, AClippedSunIsFourTimesTheSkysLightAndAutoNeedsAnImageSky) {
  Cubemap cube = makeGradientSky(glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0), 64);
  const glm::dvec3 d = glm::normalize(glm::dvec3(-0.5, 0.5, 0.2)), sky(0.3, 0.35, 0.45);
  paintSun(cube, d, sky, glm::dvec3(5.0), 1.0);  // an 8-bit image: the sun is white, 1
  const SH9 sh = projectSH9(cube);
  const SunEstimate e = estimateSun(cube, d, sh);
  EXPECT_FALSE(e.measured);
  const glm::dvec3 level = shIrradianceOverPi(sh, {0.0, 1.0, 0.0});
  EXPECT_NEAR(e.irradiance,
              kClippedSunToSky * M_PI * (0.2126 * level.x + 0.7152 * level.y + 0.0722 * level.z),
              1e-9);
  EXPECT_NEAR(0.2126 * e.colour.x + 0.7152 * e.colour.y + 0.0722 * e.colour.z, 1.0, 1e-9);
  // "auto" is for image skies; anything else is refused by its key.
  for (const char* key : {"intensity", "colour"}) {
    const std::string text = std::string(R"({"sun": {")") + key + R"(": "auto"}})";
    try {
      loadSkyAsset(parseScene(text, "auto.json", "."));
      ADD_FAILURE() << key << ": a procedural sky has no sun to measure";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(std::string("sun.") + key), std::string::npos)
          << err.what();
    }
    EXPECT_THROW(
        parseScene(std::string(R"({"sun": {")") + key + R"(": "bright"}})", "auto.json", "."),
        InputError);
  }
}
