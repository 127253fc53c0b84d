#include "sky/sky_asset.h"

#include <chrono>
#include <cmath>

#include "core/error.h"

namespace terra {

glm::dvec3 skyFrameFromWorld(const Scene& s, const glm::dvec3& d) {
  const double a = glm::radians(s.sky.rotationDeg), c = std::cos(a), sn = std::sin(a);
  return {c * d.x + sn * d.z, d.y, -sn * d.x + c * d.z};
}

glm::dvec3 worldFromSkyFrame(const Scene& s, const glm::dvec3& d) {
  const double a = glm::radians(s.sky.rotationDeg), c = std::cos(a), sn = std::sin(a);
  return {c * d.x - sn * d.z, d.y, sn * d.x + c * d.z};
}

SkyAsset loadSkyAsset(const Scene& scene) {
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
      a.cube = makeProceduralSky(p);
      a.source = "procedural";
    }
    a.drawSunDisc = sky.sunDisc.value_or(true);
  }
  if (scene.sun.autoDirection) a.foundSunDirection = findSunDirection(a.cube);
  // SH9 holds only bands 0-2: a 32-pixel copy of the sky gives the same coefficients to
  // a few parts in a thousand at a fraction of the cost of the full faces.
  a.sh = projectSH9(downsampleCubemap(a.cube, 32));
  a.hash = cubemapHash(a.cube);
  a.loadMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

}  // namespace terra
