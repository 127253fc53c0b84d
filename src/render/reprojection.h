// Temporal reprojection for the viewer's moving frames (shaders/render/reproject.frag):
// each frame traces one pixel of every block x block square of the image (Renderer::
// renderInterleaved: a quarter of the work in 2x2 blocks, a ninth in 3x3, a sixteenth in
// 4x4), a different one in turn, and takes the others from the previous resolved frame,
// reprojected through the camera's motion and kept only where the surface they show
// still lies on the pixel's ray; the rest (disocclusions, the image's edges, the first
// frame) are interpolated from the fresh samples. With the camera still, block^2 frames
// hold every pixel traced exactly as a full frame traces it.
//
// The viewer trades the block's size against the resolution: a view too costly for its
// frame rate at half resolution in 2x2 blocks keeps that resolution and traces sparser
// blocks, so that what stays still in the view stays sharp (src/viewer/viewer.cpp).
#pragma once

#include <limits>
#include <memory>

#include <glm/glm.hpp>

#include "core/ids.h"
#include "scene/scene.h"

namespace terra {

class ProgramCache;
class Renderer;

class Reprojection {
 public:
  Reprojection();  // a GL context must be current, as for every call below
  ~Reprojection();
  Reprojection(const Reprojection&) = delete;
  Reprojection& operator=(const Reprojection&) = delete;

  // The block sides frame() takes: 2 (the least that reprojects) to 4 (a sixteenth of
  // the pixels; sparser leaves too few fresh samples to reproject a moving view by).
  static constexpr int kMinBlock = 2, kMaxBlock = 4;

  // The size to trace at for a wanted image size: each side rounded up to a multiple of
  // block, and on to the next where the side, or the side over block, would be a power
  // of two. (llvmpipe compiles a shader anew for each combination of its textures' sides
  // being powers of two or not, about 200 ms each: a moving frame of such a size, of the
  // trace, the resolve or the display, would wait for it.)
  static glm::ivec2 imageSize(int width, int height, int block);

  // One moving frame of a width x height image (both multiples of block, in kMinBlock ..
  // kMaxBlock) of the scene from its camera: traces this frame's pixel of each block with
  // the renderer and resolves it against the history (of any size and block), which it
  // then replaces.
  //
  // traceBudgetMs bounds the trace: a frame with a history traces its kBands bands of
  // rows one at a time, each started only where one as slow as those before would still
  // end within the budget (the rest at once when it would take well under the time
  // left), and takes the pixels of the bands it leaves from the history alone,
  // reprojected by the history's own depths.
  // The next frame starts with the first band left, and each band keeps its own turn in
  // the block's order, so that a band left behind misses none of its pixels. The first
  // band is always traced; a frame without a history traces all of them.
  void frame(Renderer& renderer, const Scene& scene, int width, int height, int block,
             double traceBudgetMs = std::numeric_limits<double>::infinity());
  static constexpr int kBands = ids::kReprojectBands;
  // Forget the history (a jump of the camera, a new scene): the next frame interpolates.
  void reset();
  // The last frame's trace, ms: what scales with the pixels traced, where the resolve
  // (and the display) scale with the image's.
  double lastTraceMs() const;
  // The share of the rows the last frame traced: 1, or less where it ran out of budget.
  double lastTracedFraction() const;

  // The last resolved frame: RGB linear radiance; alpha the distance of each pixel's
  // surface, metres (-1 for the sky, -2 where interpolated), not a sample count.
  unsigned texture() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace terra
