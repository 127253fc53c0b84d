// A scene's terrain, loaded on the CPU and ready for Renderer::setTerrain: the
// heightfield and where it sits, its cone map when the method needs one, and the
// material textures when the scene uses them. No GL: bad input fails here, before any
// context exists. Loading changes nothing in the scene; placing objects on the ground
// is prepareScene's (render/prepare_scene.h).
#pragma once

#include <array>
#include <optional>

#include "core/image_io.h"
#include "scene/scene.h"
#include "terrain/cone_map.h"
#include "terrain/heightfield.h"
#include "terrain/max_mip.h"

namespace terra {

// The largest side, in samples, that render.method = auto marches by cone. Up to it the
// cone map's bake takes at most about 12 s, once (2049², docs/benchmarks.md), and is
// cached; beyond it auto takes maxmip, which needs no bake (the cone bake of an 8193²
// map takes minutes) and costs 15-40% more a frame. `terramarch bake` and
// render.method = cone serve a large map that is rendered often.
inline constexpr int kAutoConeMaxSamples = 2049;

// The method m stands for on hf: m itself, unless it is auto.
MarchMethod resolveMarchMethod(MarchMethod m, const Heightfield& hf);

struct TerrainAsset {
  Heightfield heightfield;
  // The file's size when it was larger than kMaxHeightmapSamples a side and heightfield
  // holds it resampled to fit (0, 0 otherwise).
  glm::ivec2 downsampledFrom{0, 0};
  TerrainFrame frame;
  std::optional<ConeMap> cones;  // for cone
  double coneBakeMs = 0.0;
  bool coneFromCache = false;
  std::optional<ConeMap> relaxedCones;  // for relaxed and relaxed_binary
  double relaxedBakeMs = 0.0;
  bool relaxedFromCache = false;
  std::optional<MaxMip> maxMip;  // for maxmip
  double maxMipBuildMs = 0.0;
  int anisotropy = 1;              // maximum anisotropy of the material textures
  std::array<Image, 3> materials;  // rock, grass, snow albedo textures, sRGB-encoded; empty unless
                                   // usesMaterialTextures
  Image colourMap;                 // terrain.colour_map, sRGB-encoded RGB; empty when unused
};

// Which acceleration data to load: by default what the scene's method needs (cone: the
// cone map, and the pyramid that a long ray goes on through; maxmip: the pyramid); the
// bench asks for all, to run every method on one asset.
struct TerrainAccel {
  bool cones = false;
  bool maxMip = false;
  bool relaxedCones = false;
  static TerrainAccel forMethod(MarchMethod m) {
    return {m == MarchMethod::Cone, m == MarchMethod::Cone || m == MarchMethod::MaxMip,
            m == MarchMethod::Relaxed || m == MarchMethod::RelaxedBinary};
  }
  static TerrainAccel all() { return {true, true, true}; }
};

// Whether the asset holds the acceleration data method m marches over.
inline bool hasAccelFor(const TerrainAsset& a, MarchMethod m) {
  const TerrainAccel need = TerrainAccel::forMethod(m);
  return (a.cones || !need.cones) && (a.maxMip || !need.maxMip) &&
         (a.relaxedCones || !need.relaxedCones);
}

// Reads the scene's heightmap (a flat 2x2 plane when none is named), loads or bakes the
// cone map and builds the max-mip pyramid as accel asks (by default what the scene's
// method, resolved on the map, needs). A map larger than
// kMaxHeightmapSamples a side is resampled to fit, with a warning on stderr (one texture
// holds it; tiling over several is not done). Throws InputError for a bad heightmap or
// texture.
TerrainAsset loadTerrainAsset(const Scene& scene, std::optional<TerrainAccel> accel = std::nullopt);
// (Re)loads the material textures the scene needs (none unless usesMaterialTextures).
void loadTerrainMaterials(const Scene& scene, TerrainAsset& asset);

}  // namespace terra
