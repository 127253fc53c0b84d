#include "render/prepare_scene.h"

#include "core/error.h"
#include "sdf/sdf_scene.h"

namespace terra {

void resolveAutoSun(Scene& scene, const SkyAsset& sky) {
  SunDesc& sun = scene.sun;
  if (sun.autoDirection) {
    TM_CHECK_MSG(sky.foundSunDirection.has_value(), "an auto sun needs the sky's sun direction");
    sun.direction = worldFromSkyFrame(scene, *sky.foundSunDirection);
  }
  if (sun.autoIntensity || sun.autoColour) {
    TM_CHECK_MSG(sky.foundSun.has_value(), "an auto sun needs the sky's measured sun");
    // The image is scaled by sky.intensity in the shader, so its sun is too.
    if (sun.autoIntensity) sun.intensity = sky.foundSun->irradiance * scene.sky.intensity;
    if (sun.autoColour) sun.colour = sky.foundSun->colour;
  }
}

void prepareScene(Scene& scene, const SkyAsset& sky, const TerrainAsset& terrain) {
  scene.render.method = resolveMarchMethod(scene.render.method, terrain);
  resolveAutoSun(scene, sky);
  placeOnGround(scene, terrain.heightfield, terrain.frame);
}

}  // namespace terra
