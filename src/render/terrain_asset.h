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

// render.method = auto marches by cone where the asset holds a cone map, and by maxmip
// (exact too, no bake, 15-40% more a frame) where it does not. Loading gives it one when
// the cache holds it, or when the work pays for its bake: the cone map saves about
// 0.1 us a sample (the default scene, 960x540 at 4 spp: 0.88 -> 0.62 s a frame) and its
// bake costs about 2 us a cell on this 2-core machine (1025²: 2.1 s), so a bake pays from
// about 20 samples a cell on (a 1025² map: ten 1920x1080 images at 1 spp). The work is
// this render's and every earlier one's on the same map without a cone map, summed in
// the cache: maxmip is rented until its rent reaches the bake's price, then the cone map
// is bought, which costs at most twice what knowing the future would (ski rental). So a
// first headless image of the default scene takes maxmip, about the tenth bakes, and the
// viewer and large renders bake at once. Both methods are exact: their 8-bit images of
// the default scene are the same (docs/benchmarks.md).
inline constexpr double kConeBakeBreakEvenSamplesPerCell = 20.0;
// The largest side, in samples, whose cone map auto bakes: beyond it a bake takes
// minutes (8193²: 4.7), so auto bakes only up to 2049² (at most about 12 s, once) and
// uses a larger map's cone map only when `terramarch bake` has cached it.
inline constexpr int kAutoConeMaxSamples = 2049;

// The work a load is for, in samples traced (pixels x samples per pixel x images): it
// decides whether auto bakes. kOneImage: one image at the scene's render size and spp;
// kUnboundedWork: the viewer, whose frames go on until the user stops.
inline constexpr double kOneImage = 0.0;
inline constexpr double kUnboundedWork = 1e300;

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

// The method m stands for on the loaded asset: m itself, unless it is auto.
MarchMethod resolveMarchMethod(MarchMethod m, const TerrainAsset& a);

// Whether the asset holds the acceleration data method m marches over.
inline bool hasAccelFor(const TerrainAsset& a, MarchMethod m) {
  const TerrainAccel need = TerrainAccel::forMethod(m);
  return (a.cones || !need.cones) && (a.maxMip || !need.maxMip) &&
         (a.relaxedCones || !need.relaxedCones);
}

// Reads the scene's heightmap (a flat 2x2 plane when none is named), loads or bakes the
// cone map and builds the max-mip pyramid as accel asks (by default what the scene's
// method needs; for auto, as plannedSamples decides, above). A map larger than
// kMaxHeightmapSamples a side is resampled to fit, with a warning on stderr (one texture
// holds it; tiling over several is not done). Throws InputError for a bad heightmap or
// texture.
TerrainAsset loadTerrainAsset(const Scene& scene, std::optional<TerrainAccel> accel = std::nullopt,
                              double plannedSamples = kOneImage);
// (Re)loads the material textures the scene needs (none unless usesMaterialTextures).
void loadTerrainMaterials(const Scene& scene, TerrainAsset& asset);

}  // namespace terra
