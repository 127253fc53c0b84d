// The GL renderer: one full-screen shader pass per sample, drawn tile by tile into
// float render targets and accumulated additively (progressive: each pass refines the
// whole image), then read back. Shared by every front end through render/session.h.
#pragma once

#include <functional>
#include <memory>

#include "render/render_stats.h"
#include "render/terrain_asset.h"
#include "scene/scene.h"
#include "sky/sky_asset.h"

namespace terra {

class GLContext;

class Renderer {
 public:
  explicit Renderer(GLContext& context);  // the context must be current
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads the heightfield, cone map and material textures. The renderer keeps a
  // pointer to terrain, which must outlive its use.
  void setTerrain(const TerrainAsset& terrain);
  // Uploads the sky cube with its mip chain, prefilters (or loads from the cache) the
  // specular chain, and sets the SH block. Compiles nothing the terrain pass uses.
  void setSky(const SkyAsset& sky, const Scene& scene);
  double skyPrefilterMs() const;
  bool skyPrefilterFromCache() const;
  double lastCompileMs() const;

  // Interactive use (the viewer): adds one jittered sample of the scene at the given
  // size to the accumulation target, cleared when sampleIndex is 0; no readback. The
  // target's RGB is the sum of the samples so far.
  void renderSample(const Scene& scene, int width, int height, int sampleIndex);
  unsigned radianceTexture() const;
  // All of scene.render.spp samples, read back; progress(done, total) after each tile.
  RenderOutput render(const Scene& scene, const std::function<void(int, int)>& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace terra
