#include "sky/sky_asset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/hash.h"
#include "sky/sky_frame.h"

namespace terra {

glm::dvec3 skyFrameFromWorld(const Scene& s, const glm::dvec3& d) {
  return SkyTurn(s.sky.rotationDeg).skyFromWorld(d);
}

glm::dvec3 worldFromSkyFrame(const Scene& s, const glm::dvec3& d) {
  return SkyTurn(s.sky.rotationDeg).worldFromSky(d);
}

namespace {

// Bump when the procedural sky or its clouds change what they compute.
constexpr int kProceduralSkyVersion = 2;  // 2: the clouds' own simplex noise

// Larger procedural skies are not cached: an entry of 1024-pixel faces would take 75 MB.
constexpr int kMaxCachedSkyFace = 512;

// The procedural sky is a pure function of its parameters, and with clouds it costs about
// a second at 256-pixel faces: it is cached like the cone map, keyed by every parameter.
Cubemap proceduralSkyCached(const ProceduralSkyParams& p) {
  if (p.size > kMaxCachedSkyFace) return makeProceduralSky(p);
  const std::array<double, 7> c = p.clouds.shapeKey();
  const double key[] = {double(kProceduralSkyVersion),
                        p.sunDirection.x,
                        p.sunDirection.y,
                        p.sunDirection.z,
                        p.sunIrradiance,
                        p.turbidity,
                        p.groundAlbedo.x,
                        p.groundAlbedo.y,
                        p.groundAlbedo.z,
                        double(p.size),
                        c[0],
                        c[1],
                        c[2],
                        c[3],
                        c[4],
                        c[5],
                        c[6]};
  const std::string path =
      (std::filesystem::path(cacheDirectory()) /
       ("sky-procedural-v" + std::to_string(kProceduralSkyVersion) + "-" + std::to_string(p.size) +
        "-" + hex64(fnv1a64(key, sizeof key)) + ".bin"))
          .string();
  const size_t faceFloats = size_t(p.size) * size_t(p.size) * 3;
  std::vector<float> data(faceFloats * 6);
  if (readCacheFile(path, data.data(), data.size() * sizeof(float)) &&
      std::all_of(data.begin(), data.end(),
                  [](float v) { return std::isfinite(v) && v >= 0.0f; })) {
    Cubemap cube;
    cube.size = p.size;
    for (size_t f = 0; f < 6; ++f) {
      cube.faces[f] = makeImage(p.size, p.size, 3);
      std::copy_n(data.begin() + std::ptrdiff_t(f * faceFloats), faceFloats,
                  cube.faces[f].pixels.begin());
    }
    return cube;
  }
  Cubemap cube = makeProceduralSky(p);
  for (size_t f = 0; f < 6; ++f)
    std::copy_n(cube.faces[f].pixels.begin(), faceFloats,
                data.begin() + std::ptrdiff_t(f * faceFloats));
  writeCacheFile(path, data.data(), data.size() * sizeof(float));
  return cube;
}

}  // namespace

SkyAsset loadSkyAsset(const Scene& scene, bool preview) {
  auto t0 = std::chrono::steady_clock::now();
  SkyAsset a;
  const SkyDesc& sky = scene.sky;
  if (sky.type == SkyType::Cubemap) {
    a.cube = sky.faces[0].empty() ? loadCubemap(sky.cubemap, sky.maxFaceSize)
                                  : loadCubemapFaces(sky.faces, sky.maxFaceSize);
    a.source = sky.faces[0].empty() ? sky.cubemap : sky.faces[0];
    a.drawSunDisc = sky.sunDisc.value_or(false);
  } else {
    if (scene.sun.autoDirection)
      throw InputError(scene.file + ": sun.direction",
                       "'auto' needs a cubemap sky to find the sun in");
    if (scene.sun.autoIntensity || scene.sun.autoColour)
      throw InputError(scene.file + (scene.sun.autoIntensity ? ": sun.intensity" : ": sun.colour"),
                       "'auto' needs a cubemap sky to measure the sun in");
    const glm::dvec3 sunInSky = skyFrameFromWorld(scene, scene.sun.direction);
    if (sky.type == SkyType::Gradient) {
      a.cube = makeGradientSky(sky.zenith, sky.horizon, sky.ground, sky.resolution);
      a.source = "gradient";
    } else {
      ProceduralSkyParams p;
      p.sunDirection = sunInSky;
      p.sunIrradiance = scene.sun.intensity;
      p.turbidity = sky.turbidity;
      p.size = sky.resolution;
      if (!preview) p.clouds = sky.clouds;
      a.cube = preview ? makeProceduralSky(p) : proceduralSkyCached(p);
      // The disc is drawn by the shader over the cube: a cloud in front of it hides it.
      if (p.clouds.any())
        a.sunDiscVisibility =
            traceClouds(sky.clouds, {sunInSky, scene.sun.intensity, sky.turbidity, {}, {}},
                        glm::normalize(sunInSky), 0.5, 0.0)
                .transmittance;
      a.source = "procedural";
    }
    a.drawSunDisc = sky.sunDisc.value_or(true);
  }
  if (scene.sun.autoDirection) a.foundSunDirection = findSunDirection(a.cube);
  // SH9 holds only bands 0-2: a 32-pixel copy of the sky gives the same coefficients to
  // a few parts in a thousand at a fraction of the cost of the full faces.
  a.sh = projectSH9(downsampleCubemap(a.cube, 32));
  if (sky.type == SkyType::Cubemap && (scene.sun.autoIntensity || scene.sun.autoColour)) {
    const glm::dvec3 sunInSky = a.foundSunDirection
                                    ? *a.foundSunDirection
                                    : skyFrameFromWorld(scene, glm::normalize(scene.sun.direction));
    a.foundSun = estimateSun(a.cube, sunInSky, a.sh);
    // The measured sun lights the scene as the sun: left in the image, the image-based
    // light would count it a second time.
    if (a.foundSun->measured && scene.sun.autoIntensity) {
      removeSun(a.cube, sunInSky, *a.foundSun);
      a.sh = projectSH9(downsampleCubemap(a.cube, 32));
    }
  }
  a.hash = cubemapHash(a.cube);
  a.loadMs = msSince(t0);
  return a;
}

}  // namespace terra
