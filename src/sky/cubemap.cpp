#include "sky/cubemap.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>

#include "core/error.h"
#include "core/input_file.h"
#include "core/tonemap.h"
#include "core/hash.h"
#include "core/parallel.h"
#include "core/tonemap.h"
#include "sky/atmosphere.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

constexpr double kPi = std::numbers::pi;

Image blankFace(int size) {
  return makeImage(size, size, 3);
}

// RGB copy of a sub-rectangle, optionally rotated by 180 degrees.
Image crop(const Image& src, int x0, int y0, int size, bool rotate180) {
  Image f = blankFace(size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int sx = rotate180 ? x0 + size - 1 - x : x0 + x;
      int sy = rotate180 ? y0 + size - 1 - y : y0 + y;
      for (int c = 0; c < 3; ++c) f.at(x, y, c) = src.at(sx, sy, std::min(c, src.channels - 1));
    }
  return f;
}

Image halve(const Image& f) {
  Image h = blankFace(f.width / 2);
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x)
      for (int c = 0; c < 3; ++c)
        h.at(x, y, c) = 0.25f * (f.at(2 * x, 2 * y, c) + f.at(2 * x + 1, 2 * y, c) +
                                 f.at(2 * x, 2 * y + 1, c) + f.at(2 * x + 1, 2 * y + 1, c));
  return h;
}

// 8-bit samples arrive as k/255 exactly: decode through a 256-entry table.
void linearise(Image& img) {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int k = 0; k < 256; ++k) t[size_t(k)] = srgbDecode(float(k) / 255.0f);
    return t;
  }();
  for (float& v : img.pixels) v = table[size_t(std::clamp(int(std::lround(v * 255.0f)), 0, 255))];
}

// The GPU holds the sky as half floats: brighter radiance would become infinite there.
constexpr float kMaxSkyRadiance = 65504.0f;

// Reads an image as linear RGB: 8-bit samples are sRGB-encoded. A NaN or infinite texel
// is an error naming it; negative radiance is repaired to 0 and radiance above the half
// float's range to kMaxSkyRadiance (docs/scene-format.md, sky.cubemap).
Image readLinear(const std::string& path) {
  ImageFileInfo info;
  Image img = readImage(path, &info);
  checkFiniteImage(img, path, "sky texel");
  if (!info.isFloat && info.bitsPerSample <= 8) linearise(img);
  for (float& v : img.pixels) v = std::clamp(v, 0.0f, kMaxSkyRadiance);
  return img;
}

void fitFaces(Cubemap& c, int maxFaceSize) {
  while (c.size > maxFaceSize && c.size % 2 == 0) {
    for (auto& f : c.faces) f = halve(f);
    c.size /= 2;
  }
}

const std::map<std::string, int>& faceNames() {
  static const std::map<std::string, int> names = {
      {"px", 0},     {"posx", 0}, {"right", 0}, {"rt", 0},  {"nx", 1},   {"negx", 1},  {"left", 1},
      {"lf", 1},     {"py", 2},   {"posy", 2},  {"top", 2}, {"up", 2},   {"ny", 3},    {"negy", 3},
      {"bottom", 3}, {"down", 3}, {"dn", 3},    {"pz", 4},  {"posz", 4}, {"front", 4}, {"ft", 4},
      {"nz", 5},     {"negz", 5}, {"back", 5},  {"bk", 5}};
  return names;
}

bool isImageFile(const fs::path& p) {
  static const char* exts[] = {".png", ".jpg",  ".jpeg", ".hdr", ".exr",
                               ".tif", ".tiff", ".bmp",  ".tga"};
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  for (const char* x : exts)
    if (e == x) return true;
  return false;
}

}  // namespace

glm::dvec3 cubeDirection(int face, double s, double t) {
  const double a = 2.0 * s - 1.0, b = 2.0 * t - 1.0;
  switch (face) {
    case 0:
      return {1.0, -b, -a};
    case 1:
      return {-1.0, -b, a};
    case 2:
      return {a, 1.0, b};
    case 3:
      return {a, -1.0, -b};
    case 4:
      return {a, -b, 1.0};
    default:
      return {-a, -b, -1.0};
  }
}

void cubeFaceCoords(const glm::dvec3& d, int& face, double& s, double& t) {
  const glm::dvec3 a = glm::abs(d);
  double sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0 ? 0 : 1;
    ma = a.x;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (a.y >= a.z) {
    face = d.y >= 0 ? 2 : 3;
    ma = a.y;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
  } else {
    face = d.z >= 0 ? 4 : 5;
    ma = a.z;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
  }
  s = 0.5 * (sc / ma + 1.0);
  t = 0.5 * (tc / ma + 1.0);
}

double texelSolidAngle(int x, int y, int size) {
  // Exact integral of the solid angle over the texel's square on the unit cube face.
  auto area = [](double u, double v) { return std::atan2(u * v, std::sqrt(u * u + v * v + 1.0)); };
  const double inv = 1.0 / size;
  const double u0 = 2.0 * x * inv - 1.0, u1 = 2.0 * (x + 1) * inv - 1.0;
  const double v0 = 2.0 * y * inv - 1.0, v1 = 2.0 * (y + 1) * inv - 1.0;
  return area(u0, v0) - area(u0, v1) - area(u1, v0) + area(u1, v1);
}

// Bilinear on one face at its coordinates (s, t) in [0, 1]^2, clamped to its texels.
static glm::vec3 sampleFace(const Image& f, int size, double s, double t) {
  const double fx = std::clamp(s * size - 0.5, 0.0, double(size - 1));
  const double fy = std::clamp(t * size - 0.5, 0.0, double(size - 1));
  const int x0 = int(fx), y0 = int(fy);
  const int x1 = std::min(x0 + 1, size - 1), y1 = std::min(y0 + 1, size - 1);
  const float ax = float(fx - x0), ay = float(fy - y0);
  glm::vec3 r;
  for (int c = 0; c < 3; ++c)
    r[c] = (f.at(x0, y0, c) * (1 - ax) + f.at(x1, y0, c) * ax) * (1 - ay) +
           (f.at(x0, y1, c) * (1 - ax) + f.at(x1, y1, c) * ax) * ay;
  return r;
}

glm::vec3 sampleCubemap(const Cubemap& cube, const glm::dvec3& worldDir) {
  int face;
  double s, t;
  cubeFaceCoords(cubeFromWorld(worldDir), face, s, t);
  return sampleFace(cube.faces[size_t(face)], cube.size, s, t);
}

static std::array<double, 9> shBasis(const glm::dvec3& d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.282094792,
          0.488602512 * y,
          0.488602512 * z,
          0.488602512 * x,
          1.092548431 * x * y,
          1.092548431 * y * z,
          0.315391565 * (3.0 * z * z - 1.0),
          1.092548431 * x * z,
          0.546274215 * (x * x - y * y)};
}

SH9 projectSH9(const Cubemap& cube) {
  SH9 sh;
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < cube.size; ++y)
      for (int x = 0; x < cube.size; ++x) {
        const glm::dvec3 d = glm::normalize(
            worldFromCube(cubeDirection(face, (x + 0.5) / cube.size, (y + 0.5) / cube.size)));
        const double w = texelSolidAngle(x, y, cube.size);
        const glm::dvec3 L(cube.texel(face, x, y));
        const auto b = shBasis(d);
        for (int i = 0; i < 9; ++i) sh.c[size_t(i)] += L * (b[size_t(i)] * w);
      }
  return sh;
}

static constexpr double kBandScale[9] = {1.0,  2.0 / 3, 2.0 / 3, 2.0 / 3, 0.25,
                                         0.25, 0.25,    0.25,    0.25};

glm::dvec3 shIrradianceOverPi(const SH9& sh, const glm::dvec3& n) {
  const auto b = shBasis(n);
  glm::dvec3 e(0.0);
  for (int i = 0; i < 9; ++i) e += sh.c[size_t(i)] * (kBandScale[i] * b[size_t(i)]);
  return e;
}

std::array<glm::vec4, 9> shShaderCoefficients(const SH9& sh) {
  std::array<glm::vec4, 9> k{};
  for (int i = 0; i < 9; ++i)
    k[size_t(i)] = glm::vec4(glm::vec3(sh.c[size_t(i)] * kBandScale[i]), 0.0f);
  return k;
}

Cubemap downsampleCubemap(const Cubemap& cube, int maxSize) {
  Cubemap small = cube;
  fitFaces(small, maxSize);
  return small;
}

Cubemap upsampleCubemapSmooth(const Cubemap& cube, int factor) {
  TM_CHECK(factor >= 1 && cube.size > 0);
  Cubemap out;
  out.size = cube.size * factor;
  const double n = cube.size, m = out.size;
  for (int face = 0; face < 6; ++face) {
    out.faces[size_t(face)] = makeImage(out.size, out.size, 3);
    Image& f = out.faces[size_t(face)];
    const Image& src = cube.faces[size_t(face)];
    // Bilinear at face coordinates (s, t): on the face itself where the four texels are
    // its own (nearly every tap), else along the direction, through sampleCubemap, which
    // finds the face it meets.
    auto bilinear = [&](double s, double t) -> glm::vec3 {
      const double fx = s * n - 0.5, fy = t * n - 0.5;
      if (fx < 0.0 || fy < 0.0 || fx > n - 1.0 || fy > n - 1.0)
        return sampleCubemap(cube, worldFromCube(cubeDirection(face, s, t)));
      return sampleFace(src, cube.size, s, t);
    };
    parallelRows(out.size, [&](int y) {
      for (int x = 0; x < out.size; ++x) {
        // The cubic B-spline as four bilinear taps (Sigg & Hadwiger, GPU Gems 2 ch. 20),
        // in the source face's texel coordinates; a tap past the face's edge is the
        // direction through the face's plane there, which meets its neighbour.
        const glm::dvec2 st((x + 0.5) / m * n - 0.5, (y + 0.5) / m * n - 0.5);
        const glm::dvec2 i = glm::floor(st), fr = st - i;
        const glm::dvec2 f2 = fr * fr, f3 = f2 * fr;
        const glm::dvec2 w0 = (1.0 - 3.0 * fr + 3.0 * f2 - f3) / 6.0;
        const glm::dvec2 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
        const glm::dvec2 w3 = f3 / 6.0;
        const glm::dvec2 g0 = w0 + w1, g1 = 1.0 - g0;
        const glm::dvec2 t0 = (i - 1.0 + w1 / g0 + 0.5) / n, t1 = (i + 1.0 + w3 / g1 + 0.5) / n;
        const glm::vec3 c =
            float(g0.y) *
                (float(g0.x) * bilinear(t0.x, t0.y) + float(g1.x) * bilinear(t1.x, t0.y)) +
            float(g1.y) * (float(g0.x) * bilinear(t0.x, t1.y) + float(g1.x) * bilinear(t1.x, t1.y));
        for (int ch = 0; ch < 3; ++ch) f.at(x, y, ch) = c[ch];
      }
    });
  }
  return out;
}

namespace {

double luminanceOf(const glm::dvec3& c) {
  return luminance709(c.x, c.y, c.z);
}

// Calls fn(face, x, y, d) for every texel of the cube, d its centre's unit world direction.
template <typename Fn>
void forEachTexelDirection(const Cubemap& cube, Fn&& fn) {
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < cube.size; ++y)
      for (int x = 0; x < cube.size; ++x)
        fn(face, x, y,
           glm::normalize(
               worldFromCube(cubeDirection(face, (x + 0.5) / cube.size, (y + 0.5) / cube.size))));
}

}  // namespace

glm::dvec3 findSunDirection(const Cubemap& cube) {
  // Work on a small copy: the sun spans a few texels at most, and blurring it into a
  // region makes a bright cloud edge lose to a genuinely bright area.
  const Cubemap small = downsampleCubemap(cube, 32);
  double best = -1.0;
  glm::dvec3 bestDir(0, 1, 0);
  forEachTexelDirection(small, [&](int face, int x, int y, const glm::dvec3& d) {
    const double lum = luminanceOf(small.texel(face, x, y));
    if (lum > best) {
      best = lum;
      bestDir = d;
    }
  });
  // Centroid of the full-resolution texels near the peak that are at least half as
  // bright as the brightest of them.
  glm::dvec3 sum(0.0);
  double peak = 0.0;
  std::vector<std::pair<glm::dvec3, double>> near;
  forEachTexelDirection(cube, [&](int face, int x, int y, const glm::dvec3& d) {
    if (glm::dot(d, bestDir) < 0.985) return;  // within about 10 degrees
    const double lum = luminanceOf(cube.texel(face, x, y));
    peak = std::max(peak, lum);
    near.push_back({d, lum});
  });
  for (const auto& [d, lum] : near)
    if (lum >= 0.5 * peak) sum += d * lum;
  return glm::length(sum) > 0.0 ? glm::normalize(sum) : bestDir;
}

namespace {

// The sky around the sun: the texel of median luminance in the ring 6 to 10 degrees out.
glm::dvec3 skyAroundSun(const Cubemap& cube, const glm::dvec3& sun) {
  const double inner = std::cos(glm::radians(6.0)), outer = std::cos(glm::radians(10.0));
  std::vector<std::pair<double, glm::dvec3>> ring;
  forEachTexelDirection(cube, [&](int face, int x, int y, const glm::dvec3& d) {
    const double c = glm::dot(d, sun);
    if (c > inner || c < outer) return;
    const glm::dvec3 t(cube.texel(face, x, y));
    ring.push_back({luminanceOf(t), t});
  });
  if (ring.empty()) return glm::dvec3(0.0);
  std::nth_element(ring.begin(), ring.begin() + std::ptrdiff_t(ring.size() / 2), ring.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return ring[ring.size() / 2].second;
}

// Calls fn(face, x, y, texel) for every texel within kSunRegionDegrees of sun.
template <typename Fn>
void forEachSunTexel(const Cubemap& cube, const glm::dvec3& sun, Fn&& fn) {
  const double region = std::cos(glm::radians(kSunRegionDegrees));
  forEachTexelDirection(cube, [&](int face, int x, int y, const glm::dvec3& d) {
    if (glm::dot(d, sun) >= region) fn(face, x, y, glm::dvec3(cube.texel(face, x, y)));
  });
}

// Above this luminance a texel cannot come from an 8-bit image (decoded to [0, 1]).
constexpr double kClippedLuminance = 1.001;

}  // namespace

SunEstimate estimateSun(const Cubemap& cube, const glm::dvec3& sunDirection, const SH9& sh) {
  const glm::dvec3 sun = glm::normalize(sunDirection);
  const glm::dvec3 around = skyAroundSun(cube, sun);
  glm::dvec3 excess(0.0), sum(0.0);
  double peak = 0.0;
  int count = 0;
  forEachSunTexel(cube, sun, [&](int, int x, int y, const glm::dvec3& t) {
    excess += glm::max(t - around, glm::dvec3(0.0)) * texelSolidAngle(x, y, cube.size);
    sum += t;
    peak = std::max(peak, luminanceOf(t));
    ++count;
  });
  SunEstimate e;
  e.skyAround = around;
  e.measured = peak > kClippedLuminance;
  const glm::dvec3 colour = e.measured ? excess : sum / double(std::max(count, 1));
  const double lum = luminanceOf(colour);
  e.colour = lum > 0.0 ? colour / lum : glm::dvec3(1.0);
  e.irradiance = e.measured
                     ? luminanceOf(excess)
                     : kClippedSunToSky * kPi * luminanceOf(shIrradianceOverPi(sh, {0, 1, 0}));
  return e;
}

void removeSun(Cubemap& cube, const glm::dvec3& sunDirection, const SunEstimate& estimate) {
  forEachSunTexel(
      cube, glm::normalize(sunDirection), [&](int face, int x, int y, const glm::dvec3& t) {
        for (int ch = 0; ch < 3; ++ch)
          cube.faces[size_t(face)].at(x, y, ch) = float(std::min(t[ch], estimate.skyAround[ch]));
      });
}

Cubemap cubemapFromEquirect(const Image& eq, int faceSize) {
  Cubemap c;
  c.size = faceSize;
  auto lookup = [&](const glm::dvec3& d) {
    double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi);
    double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi;
    double fx = u * eq.width - 0.5,
           fy = std::clamp(v * eq.height - 0.5, 0.0, double(eq.height - 1));
    int x0 = int(std::floor(fx)), y0 = int(fy);
    double ax = fx - x0, ay = fy - y0;
    int y1 = std::min(y0 + 1, eq.height - 1);
    auto wrap = [&](int x) { return ((x % eq.width) + eq.width) % eq.width; };
    int xa = wrap(x0), xb = wrap(x0 + 1);
    glm::dvec3 r;
    for (int ch = 0; ch < 3; ++ch) {
      int cc = std::min(ch, eq.channels - 1);
      r[ch] = (eq.at(xa, y0, cc) * (1 - ax) + eq.at(xb, y0, cc) * ax) * (1 - ay) +
              (eq.at(xa, y1, cc) * (1 - ax) + eq.at(xb, y1, cc) * ax) * ay;
    }
    return r;
  };
  for (int face = 0; face < 6; ++face) {
    c.faces[size_t(face)] = blankFace(faceSize);
    parallelRows(faceSize, [&](int y) {
      for (int x = 0; x < faceSize; ++x) {
        glm::dvec3 acc(0.0);
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            glm::dvec3 d = glm::normalize(worldFromCube(cubeDirection(
                face, (x + 0.25 + 0.5 * sx) / faceSize, (y + 0.25 + 0.5 * sy) / faceSize)));
            acc += lookup(d);
          }
        for (int ch = 0; ch < 3; ++ch) c.faces[size_t(face)].at(x, y, ch) = float(acc[ch] * 0.25);
      }
    });
  }
  return c;
}

Cubemap loadCubemapFaces(const std::array<std::string, 6>& files, int maxFaceSize) {
  Cubemap c;
  for (int i = 0; i < 6; ++i) {
    Image img = readLinear(files[size_t(i)]);
    if (img.width != img.height)
      throw InputError(files[size_t(i)], "cube face must be square, got " +
                                             std::to_string(img.width) + "x" +
                                             std::to_string(img.height));
    if (i == 0) c.size = img.width;
    if (img.width != c.size)
      throw InputError(files[size_t(i)], "cube face is " + std::to_string(img.width) +
                                             " pixels, the first face is " +
                                             std::to_string(c.size));
    c.faces[size_t(i)] = crop(img, 0, 0, c.size, false);
  }
  fitFaces(c, maxFaceSize);
  return c;
}

Cubemap loadCubemap(const std::string& path, int maxFaceSize) {
  std::error_code ec;
  if (!fs::is_directory(path, ec))
    checkInputFile(path, "sky file", kMaxImageFileBytes, "no such sky file or folder");
  if (fs::is_directory(path, ec)) {
    std::array<std::string, 6> files;
    for (const auto& e : fs::directory_iterator(path)) {
      if (!e.is_regular_file() || !isImageFile(e.path())) continue;
      std::string stem = e.path().stem().string();
      std::transform(stem.begin(), stem.end(), stem.begin(),
                     [](unsigned char ch) { return char(std::tolower(ch)); });
      auto it = faceNames().find(stem);
      if (it != faceNames().end() && files[size_t(it->second)].empty())
        files[size_t(it->second)] = e.path().string();
    }
    static const char* kFaceLabel[6] = {"px/right",  "nx/left",  "py/top",
                                        "ny/bottom", "pz/front", "nz/back"};
    for (int i = 0; i < 6; ++i)
      if (files[size_t(i)].empty())
        throw InputError(path, std::string("sky folder has no ") + kFaceLabel[i] + " face");
    return loadCubemapFaces(files, maxFaceSize);
  }
  Image img = readLinear(path);
  const int w = img.width, h = img.height;
  Cubemap c;
  if (w * 3 == h * 4) {  // horizontal cross
    c.size = w / 4;
    const int s = c.size;
    c.faces = {crop(img, 2 * s, s, s, false), crop(img, 0, s, s, false),
               crop(img, s, 0, s, false),     crop(img, s, 2 * s, s, false),
               crop(img, s, s, s, false),     crop(img, 3 * s, s, s, false)};
  } else if (w * 4 == h * 3) {  // vertical cross; -Z hangs below -Y, upside down
    c.size = w / 3;
    const int s = c.size;
    c.faces = {crop(img, 2 * s, s, s, false), crop(img, 0, s, s, false),
               crop(img, s, 0, s, false),     crop(img, s, 2 * s, s, false),
               crop(img, s, s, s, false),     crop(img, s, 3 * s, s, true)};
  } else if (h == 6 * w) {  // vertical strip, +X -X +Y -Y +Z -Z from the top
    c.size = w;
    for (int i = 0; i < 6; ++i) c.faces[size_t(i)] = crop(img, 0, i * w, w, false);
  } else if (w == 6 * h) {  // horizontal strip
    c.size = h;
    for (int i = 0; i < 6; ++i) c.faces[size_t(i)] = crop(img, i * h, 0, h, false);
  } else if (w == 2 * h) {  // equirectangular
    return cubemapFromEquirect(img, std::min(maxFaceSize, std::max(8, w / 4)));
  } else {
    throw InputError(path,
                     "sky image is " + std::to_string(w) + "x" + std::to_string(h) +
                         ": expected a 4:3 or 3:4 cross, a 1:6 or 6:1 strip, or a 2:1 panorama");
  }
  if (c.size < 1) throw InputError(path, "sky image is too small");
  fitFaces(c, maxFaceSize);
  return c;
}

Cubemap makeGradientSky(const glm::dvec3& zenith, const glm::dvec3& horizon,
                        const glm::dvec3& ground, int size) {
  Cubemap c;
  c.size = size;
  for (int face = 0; face < 6; ++face) {
    c.faces[size_t(face)] = blankFace(size);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        glm::dvec3 d =
            glm::normalize(worldFromCube(cubeDirection(face, (x + 0.5) / size, (y + 0.5) / size)));
        glm::dvec3 col = d.y >= 0 ? glm::mix(horizon, zenith, std::sqrt(d.y))
                                  : glm::mix(horizon, ground, std::sqrt(-d.y));
        for (int ch = 0; ch < 3; ++ch) c.faces[size_t(face)].at(x, y, ch) = float(col[ch]);
      }
  }
  return c;
}

Cubemap makeProceduralSky(const ProceduralSkyParams& p) {
  // Planet and atmosphere (sky/atmosphere.h), metres; scattering coefficients at sea
  // level, 1/m.
  using namespace atmosphere;
  const double Re = kPlanetRadiusMetres, Ra = kTopRadiusMetres;
  const double Hr = kRayleighScaleHeightMetres, Hm = kMieScaleHeightMetres, g = kMieAnisotropy;
  const glm::dvec3 betaR = kRayleighScattering;
  const double betaM = kMieScatteringPerTurbidity * p.turbidity;
  const double betaMExt = betaM * kMieExtinctionPerScattering;
  const glm::dvec3 eye(0.0, Re + 50.0, 0.0);
  const glm::dvec3 sun = glm::normalize(p.sunDirection);
  auto raySphere = [](const glm::dvec3& o, const glm::dvec3& d, double r, double& t0, double& t1) {
    double b = glm::dot(o, d), c = glm::dot(o, o) - r * r, disc = b * b - c;
    if (disc < 0) return false;
    double sq = std::sqrt(disc);
    t0 = -b - sq;
    t1 = -b + sq;
    return true;
  };
  // Optical depth (Rayleigh, Mie) from p towards the sun; false if the planet is in the way.
  auto sunDepth = [&](const glm::dvec3& pos, glm::dvec2& depth) {
    return opticalDepthToSpace(pos, sun, 8, depth);
  };
  auto transmittance = [&](const glm::dvec2& depth) {
    return glm::exp(-(betaR * depth.x + glm::dvec3(betaMExt * depth.y)));
  };
  auto radiance = [&](const glm::dvec3& d, glm::dvec3& viewT, bool& hitsGround, double& tGround) {
    double a0 = 0.0, a1 = 0.0, g0 = 0.0, g1 = 0.0;
    raySphere(eye, d, Ra, a0, a1);
    double tEnd = a1;
    hitsGround = raySphere(eye, d, Re, g0, g1) && g0 > 0;
    if (hitsGround) tEnd = g0;
    tGround = tEnd;
    const int n = 16;
    const double ds = tEnd / n;
    const double mu = glm::dot(d, sun);
    const double phaseR = 3.0 / (16.0 * kPi) * (1.0 + mu * mu);
    const double phaseM = 3.0 / (8.0 * kPi) * ((1 - g * g) * (1 + mu * mu)) /
                          ((2 + g * g) * std::pow(1 + g * g - 2 * g * mu, 1.5));
    glm::dvec3 sumR(0.0), sumM(0.0);
    glm::dvec2 depthView(0.0);
    for (int i = 0; i < n; ++i) {
      glm::dvec3 q = eye + d * (ds * (i + 0.5));
      double h = std::max(glm::length(q) - Re, 0.0);
      double dr = std::exp(-h / Hr) * ds, dm = std::exp(-h / Hm) * ds;
      depthView += glm::dvec2(dr, dm) * 0.5;
      glm::dvec2 depthSun;
      if (sunDepth(q, depthSun)) {
        glm::dvec3 t = transmittance(depthView + depthSun);
        sumR += t * dr;
        sumM += t * dm;
      }
      depthView += glm::dvec2(dr, dm) * 0.5;
    }
    viewT = transmittance(depthView);
    return p.sunIrradiance * (sumR * betaR * phaseR + sumM * (betaM * phaseM));
  };
  // Sky light on the ground, divided by pi: the zenith radiance is a fair proxy for the
  // hemisphere's mean.
  glm::dvec3 unusedT;
  bool unusedHit;
  double unusedT2;
  const glm::dvec3 zenithRadiance = radiance({0, 1, 0}, unusedT, unusedHit, unusedT2);
  glm::dvec2 groundSunDepth;
  const bool sunUp = sunDepth(glm::dvec3(0, Re + 1.0, 0), groundSunDepth);
  const glm::dvec3 groundIrradianceOverPi =
      (sunUp ? transmittance(groundSunDepth) * (p.sunIrradiance * std::max(sun.y, 0.0) / kPi)
             : glm::dvec3(0.0)) +
      zenithRadiance;
  const glm::dvec3 groundRadiance = p.groundAlbedo * groundIrradianceOverPi;
  const double texelRadians = 0.5 * kPi / p.size;
  CloudLighting cloudLight;
  cloudLight.sunDirection = sun;
  cloudLight.sunIrradiance = p.sunIrradiance;
  cloudLight.turbidity = p.turbidity;
  cloudLight.skyRadiance = zenithRadiance;
  cloudLight.groundRadiance = groundRadiance;

  Cubemap c;
  c.size = p.size;
  for (int face = 0; face < 6; ++face) {
    c.faces[size_t(face)] = blankFace(p.size);
    parallelRows(p.size, [&](int y) {
      for (int x = 0; x < p.size; ++x) {
        glm::dvec3 d = glm::normalize(
            worldFromCube(cubeDirection(face, (x + 0.5) / p.size, (y + 0.5) / p.size)));
        glm::dvec3 viewT;
        bool ground;
        double tg;
        glm::dvec3 L = radiance(d, viewT, ground, tg);
        if (ground) L += viewT * groundRadiance;
        if (p.clouds.any() && d.y > 0.0) {
          // A hash of the texel (PCG; Jarzynski & Olano 2020) spreads the march's first
          // step: fine noise with no pattern, where a fixed start would band.
          uint32_t h =
              uint32_t(x) + uint32_t(p.size) * (uint32_t(y) + uint32_t(p.size) * uint32_t(face));
          h = h * 747796405u + 2891336453u;
          h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
          const double jitter = double((h >> 22u) ^ h) / 4294967296.0;
          L = compositeClouds(L, traceClouds(p.clouds, cloudLight, d, jitter, texelRadians));
        }
        for (int ch = 0; ch < 3; ++ch) c.faces[size_t(face)].at(x, y, ch) = float(L[ch]);
      }
    });
  }
  return c;
}

void writeSkyImage(const Image& linear, const std::string& path) {
  if (imageExtension(path) == "exr") {
    writeExr(path, linear, {}, ExrPixelType::Half);
    return;
  }
  Image enc = linear;
  for (float& v : enc.pixels) v = srgbEncode(v);
  writePng8(path, enc);
}

void writeCubemapFaces(const Cubemap& cube, const std::string& folder, const std::string& ext) {
  static const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  std::error_code ec;
  fs::create_directories(folder, ec);
  for (int i = 0; i < 6; ++i)
    writeSkyImage(cube.faces[size_t(i)],
                  (fs::path(folder) / (std::string(names[i]) + "." + ext)).string());
}

namespace {

void paste(Image& dst, const Image& face, int x0, int y0) {
  for (int y = 0; y < face.height; ++y)
    for (int x = 0; x < face.width; ++x)
      for (int c = 0; c < 3; ++c) dst.at(x0 + x, y0 + y, c) = face.at(x, y, c);
}

}  // namespace

Image cubemapToCross(const Cubemap& cube) {
  const int s = cube.size;
  Image img = makeImage(4 * s, 3 * s, 3);
  // Where loadCubemap crops each face from, in GL order.
  const int cells[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int f = 0; f < 6; ++f) paste(img, cube.faces[size_t(f)], cells[f][0] * s, cells[f][1] * s);
  return img;
}

Image cubemapToStrip(const Cubemap& cube) {
  const int s = cube.size;
  Image img = makeImage(6 * s, s, 3);
  for (int f = 0; f < 6; ++f) paste(img, cube.faces[size_t(f)], f * s, 0);
  return img;
}

Image cubemapToEquirect(const Cubemap& cube, int width) {
  const int w = std::max(width, 2), h = w / 2;
  Image img = makeImage(w, h, 3);
  parallelRows(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      glm::dvec3 acc(0.0);
      for (int sy = 0; sy < 2; ++sy)
        for (int sx = 0; sx < 2; ++sx) {
          // The inverse of cubemapFromEquirect's lookup: u = 0.5 + atan2(x, -z) / 2pi,
          // v = acos(y) / pi.
          const double phi = ((x + 0.25 + 0.5 * sx) / w - 0.5) * 2.0 * kPi;
          const double theta = (y + 0.25 + 0.5 * sy) / h * kPi;
          const glm::dvec3 d(std::sin(phi) * std::sin(theta), std::cos(theta),
                             -std::cos(phi) * std::sin(theta));
          acc += glm::dvec3(sampleCubemap(cube, d));
        }
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = float(acc[c] * 0.25);
    }
  });
  return img;
}

uint64_t cubemapHash(const Cubemap& cube) {
  uint64_t h = fnv1a64(&cube.size, sizeof cube.size);
  for (const auto& f : cube.faces) h = fnv1a64(f.pixels.data(), f.pixels.size() * sizeof(float), h);
  return h;
}

}  // namespace terra
