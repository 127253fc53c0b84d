// The GL renderer: one full-screen shader pass per sample, drawn tile by tile into
// float render targets and accumulated additively (progressive: each pass refines the
// whole image), then read back. Shared by every front end through render/session.h.
#pragma once

#include <functional>
#include <limits>
#include <memory>

#include <glm/glm.hpp>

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
  // The same for tiles [tileBegin, tileEnd) of the sample only (tileWidth x tileHeight
  // pixels, row-major from the bottom left): the viewer refines a few at a time, so that
  // it reads input between them. The target is cleared by the first tile of sample 0. Its
  // alpha counts each pixel's samples.
  void renderSampleTiles(const Scene& scene, int width, int height, int sampleIndex, int tileBegin,
                         int tileEnd, int tileWidth, int tileHeight);
  static int tileCount(int width, int height, int tileWidth, int tileHeight);
  // llvmpipe compiles a program's machine code at its first draw: one pixel now, so that
  // the compile does not land in an interactive frame (every sample draws in the same
  // state: see Impl::beginPass). Leaves the accumulation to be cleared by the next
  // sample 0.
  void warmUp(const Scene& scene, int width, int height);
  // The viewer's moving frames (render/reprojection.h): sample 0 of image pixels
  // (block i + offset.x, block j + offset.y) of a width x height image (both multiples
  // of block; offset in {0 .. block - 1}^2), into a (width / block) x (height / block)
  // target, with its record. Only bands [bandBegin, bandEnd) of the target, bandRows of
  // its rows each from the bottom, are traced (all of it by default): the reprojection
  // stops a frame early that way when it runs out of time. clear: clear all of the
  // target first (a frame's first call; the samples add up).
  void renderInterleaved(const Scene& scene, int width, int height, int block, glm::ivec2 offset,
                         int bandRows = std::numeric_limits<int>::max(), int bandBegin = 0,
                         int bandEnd = 1, bool clear = true);
  unsigned radianceTexture() const;
  unsigned auxTexture() const;  // sample 0's per-pixel record (render_stats.h kAux*)
  // All of scene.render.spp samples, read back; progress(done, total) after each tile.
  RenderOutput render(const Scene& scene, const std::function<void(int, int)>& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace terra
