#include "render/prepare_scene.h"

#include "core/error.h"
#include "sdf/sdf_scene.h"

namespace terra {

void resolveAutoSun(Scene& scene, const SkyAsset& sky) {
  if (!scene.sun.autoDirection) return;
  TM_CHECK_MSG(sky.foundSunDirection.has_value(), "an auto sun needs the sky's sun direction");
  scene.sun.direction = worldFromSkyFrame(scene, *sky.foundSunDirection);
}

void prepareScene(Scene& scene, const SkyAsset& sky, const TerrainAsset& terrain) {
  resolveAutoSun(scene, sky);
  placeOnGround(scene, terrain.heightfield, terrain.frame);
}

}  // namespace terra
