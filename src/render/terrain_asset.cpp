#include "render/terrain_asset.h"

#include <algorithm>
#include <chrono>

#include <cstdio>

#include "core/error.h"
#include "core/input_file.h"
#include "render/features.h"

namespace terra {

void loadTerrainMaterials(const Scene& scene, TerrainAsset& a) {
  a.anisotropy = scene.render.anisotropy;
  for (size_t i = 0; i < 3; ++i) {
    a.materials[i] = Image();
    if (!usesMaterialTextures(scene)) continue;  // a constant albedo needs no textures
    a.materials[i] = readImage(scene.terrain.materialTextures[i]);
    checkFiniteImage(a.materials[i], scene.terrain.materialTextures[i], "texture texel");
    if (a.materials[i].channels < 3)
      throw InputError(scene.terrain.materialTextures[i],
                       "material texture must have RGB channels");
  }
  a.colourMap = Image();
  if (featuresFor(scene) & kFeatureColourMap) {
    a.colourMap = readImage(scene.terrain.colourMap);
    checkFiniteImage(a.colourMap, scene.terrain.colourMap, "colour map texel");
  }
}

MarchMethod resolveMarchMethod(MarchMethod m, const TerrainAsset& a) {
  if (m != MarchMethod::Auto) return m;
  return a.cones ? MarchMethod::Cone : MarchMethod::MaxMip;
}

TerrainAsset loadTerrainAsset(const Scene& scene, std::optional<TerrainAccel> wanted,
                              double plannedSamples) {
  TerrainAsset a;
  a.heightfield = scene.terrain.heightmap.empty()
                      ? makeFlatHeightfield(2, 2, 0.0f)
                      : loadHeightfield(scene.terrain.heightmap, scene.terrain.raw);
  if (a.heightfield.width > kMaxHeightmapSamples || a.heightfield.height > kMaxHeightmapSamples) {
    a.downsampledFrom = {a.heightfield.width, a.heightfield.height};
    a.heightfield = resampleToFit(a.heightfield, kMaxHeightmapSamples);
    std::fprintf(stderr,
                 "terramarch: warning: %s: %dx%d samples exceed the %d a GL texture is sure "
                 "to hold; rendering it resampled to %dx%d\n",
                 shortenForMessage(scene.terrain.heightmap).c_str(), a.downsampledFrom.x,
                 a.downsampledFrom.y, kMaxHeightmapSamples, a.heightfield.width,
                 a.heightfield.height);
  }
  a.frame = TerrainFrame::from(scene.terrain, a.heightfield);
  TerrainAccel accel = wanted.value_or(TerrainAccel::forMethod(scene.render.method));
  if (!wanted && scene.render.method == MarchMethod::Auto) {
    accel = TerrainAccel::forMethod(MarchMethod::MaxMip);
    if (std::optional<ConeMapLoad> cached = loadCachedConeMap(a.heightfield)) {
      a.cones = std::move(cached->map);
      a.coneFromCache = true;
    } else {
      const double samples =
          plannedSamples > kOneImage
              ? plannedSamples
              : double(scene.render.width) * scene.render.height * scene.render.spp;
      const double cells = double(a.heightfield.cellsX()) * a.heightfield.cellsZ();
      accel.cones = std::max(a.heightfield.width, a.heightfield.height) <= kAutoConeMaxSamples &&
                    samples >= kConeBakeBreakEvenSamplesPerCell * cells;
    }
  }
  loadTerrainMaterials(scene, a);
  if (accel.cones) {
    ConeMapLoad load = loadOrBakeConeMap(a.heightfield);
    a.cones = std::move(load.map);
    a.coneBakeMs = load.bakeSeconds * 1000.0;
    a.coneFromCache = load.fromCache;
  }
  if (accel.relaxedCones) {
    ConeMapLoad load = loadOrBakeConeMap(a.heightfield, ConeKind::Relaxed);
    a.relaxedCones = std::move(load.map);
    a.relaxedBakeMs = load.bakeSeconds * 1000.0;
    a.relaxedFromCache = load.fromCache;
  }
  if (accel.maxMip) {
    auto t0 = std::chrono::steady_clock::now();
    a.maxMip = buildMaxMip(a.heightfield);
    a.maxMipBuildMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  return a;
}

}  // namespace terra
