#include "render/terrain_asset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <cstdio>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/hash.h"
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

// The samples auto has traced on hf by maxmip, summed over runs in the cache, with
// samples (this render's) added. A damaged or foreign entry counts as none: it only
// delays a bake.
static double addAutoWork(const Heightfield& hf, double samples) {
  struct Ledger {
    uint64_t magic, hash;
    double samples;
  };
  constexpr uint64_t kLedgerMagic = 0x31764b726f77ull;  // the bytes of "worKv1"
  const std::string path =
      (std::filesystem::path(cacheDirectory()) / ("auto-work-v1-" + hex64(hf.contentHash) + ".bin"))
          .string();
  Ledger ledger{kLedgerMagic, hf.contentHash, 0.0}, stored{};
  if (readCacheFile(path, &stored, sizeof stored) && stored.magic == kLedgerMagic &&
      stored.hash == hf.contentHash && std::isfinite(stored.samples) && stored.samples > 0.0)
    ledger.samples = stored.samples;
  ledger.samples += samples;
  writeCacheFile(path, &ledger, sizeof ledger);
  return ledger.samples;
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
  // The textures first: a bad one fails before the cache is touched.
  loadTerrainMaterials(scene, a);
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
                    addAutoWork(a.heightfield, samples) >= kConeBakeBreakEvenSamplesPerCell * cells;
    }
  }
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
    a.maxMipBuildMs = msSince(t0);
  }
  return a;
}

}  // namespace terra
