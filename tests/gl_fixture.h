// One headless GL context and renderer per test process (OSMesa), made on first use.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "gl/context.h"
#include "render/renderer.h"
#include "render/session.h"
#include "scene/enums.h"
#include "scene/scene.h"

namespace terra::test {

inline Renderer& sharedRenderer() {
  static std::unique_ptr<GLContext> context = createHeadlessContext(GLBackend::OSMesa);
  static Renderer renderer(*context);
  return renderer;
}

// A terrain asset built in memory: the cone maps are baked directly (no disk cache).
inline TerrainAsset makeAsset(const Heightfield& hf, const TerrainDesc& desc) {
  TerrainAsset a;
  a.heightfield = hf;
  a.frame = TerrainFrame::from(desc, hf);
  a.cones = bakeConeMap(hf);
  a.relaxedCones = bakeRelaxedConeMap(hf);
  a.maxMip = buildMaxMip(hf);
  Scene withDesc;
  withDesc.terrain = desc;
  withDesc.terrain.materialTextures = {materialTextureDir() + "/rock.png",
                                       materialTextureDir() + "/grass.png",
                                       materialTextureDir() + "/snow.png"};
  loadTerrainMaterials(withDesc, a);
  return a;
}

inline RenderOutput renderWithSky(const Scene& scene, const TerrainAsset& asset,
                                  const SkyAsset& sky) {
  Renderer& r = sharedRenderer();
  r.setTerrain(asset);
  r.setSky(sky, scene);
  return r.render(scene);
}

// Loads the scene's sky (prefiltered chains are cached on disk by content) and renders.
inline RenderOutput renderWith(const Scene& scene, const TerrainAsset& asset) {
  return renderWithSky(scene, asset, loadSkyAsset(scene));
}

}  // namespace terra::test
