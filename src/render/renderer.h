// The headless renderer: one full-screen shader pass per sample, drawn tile by tile
// into float render targets and accumulated additively (progressive: each pass refines
// the whole image), then read back. Shared by the CLI and the viewer.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image_io.h"
#include "scene/scene.h"
#include "terrain/cone_map.h"
#include "terrain/heightfield.h"
#include "sky/sky_asset.h"

namespace terra {

class GLContext;

struct RenderStats {
  int width = 0, height = 0, spp = 0;
  std::string backend, glRenderer, glPlatform, method;
  int steps = 0;
  double frameMs = 0.0;     // all passes, bracketed by glFinish, steady clock
  double gpuQueryMs = 0.0;  // GL_TIME_ELAPSED over the same passes (unreliable on llvmpipe)
  double compileMs = 0.0;   // 0 when the program came from the cache
  double warmupMs = 0.0;    // the driver's first draws of the program (its JIT), before frameMs
  double uploadMs = 0.0;
  double skyPrefilterMs = 0.0;
  bool skyPrefilterFromCache = false;
  double stepsMean = 0.0;       // march iterations per primary ray, all pixels
  double stepsMeanInBox = 0.0;  // the same over rays that enter the terrain's box
  int stepsMax = 0;
  long nanPixels = 0;
  long budgetExhausted = 0;  // primary rays that ran out of steps
  long terrainPixels = 0;
  std::vector<std::string> defines;
};

struct RenderOutput {
  Image radiance;  // RGB linear, mean over samples, row 0 at the top
  Image aux;  // centre ray per pixel: (terrain hit t or -1, steps, budget ran out, object hit t or
              // -1)
  RenderStats stats;
};

// A loaded terrain: the heightfield, where it sits, and its cone map if the method
// needs one.
struct TerrainAsset {
  Heightfield heightfield;
  TerrainFrame frame;
  std::optional<ConeMap> cones;
  double coneBakeMs = 0.0;
  bool coneFromCache = false;
  int anisotropy = 1;              // maximum anisotropy of the material textures
  std::array<Image, 3> materials;  // rock, grass, snow albedo textures, sRGB-encoded; empty unless
                                   // usesMaterialTextures
};

// Reads the scene's heightmap (a flat 2x2 plane when none is named) and, for the cone
// method, loads or bakes its cone map. Throws InputError for a bad heightmap.
// Also rests the scene's on_ground objects on that terrain.
TerrainAsset loadTerrainAsset(Scene& scene);
// (Re)loads the material textures the scene needs (none unless usesMaterialTextures).
void loadTerrainMaterials(const Scene& scene, TerrainAsset& asset);

class Renderer {
 public:
  explicit Renderer(GLContext& context);  // the context must be current
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void setTerrain(const TerrainAsset& terrain);
  // Uploads the sky cube with its mip chain, prefilters (or loads from the cache) the
  // specular chain, and sets the SH block. Compiles nothing the terrain pass uses.
  void setSky(const SkyAsset& sky, const Scene& scene);
  double skyPrefilterMs() const;
  double lastCompileMs() const;

  // Interactive use (the viewer): adds one jittered sample of the scene at the given
  // size to the accumulation target, cleared when sampleIndex is 0; no readback. The
  // target's RGB is the sum of the samples so far.
  void renderSample(const Scene& scene, int width, int height, int sampleIndex);
  unsigned radianceTexture() const;
  bool skyPrefilterFromCache() const;
  // progress(done, total) is called after each tile.
  RenderOutput render(const Scene& scene, const std::function<void(int, int)>& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace terra
