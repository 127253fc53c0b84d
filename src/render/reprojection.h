// Temporal reprojection for the viewer's moving frames (shaders/render/reproject.frag):
// each frame traces one pixel of every 2x2 block of the image (Renderer::
// renderInterleaved, a quarter of the work), a different one of the four in turn, and
// takes the other three from the previous resolved frame, reprojected through the
// camera's motion and kept only where the surface they show still lies on the pixel's
// ray; the rest (disocclusions, the image's edges, the first frame) are interpolated
// from the fresh samples. With the camera still, four frames hold every pixel traced
// exactly as a full frame traces it.
#pragma once

#include <memory>

#include <glm/glm.hpp>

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

  // The size to trace at for a wanted image size: each side rounded up to even.
  static glm::ivec2 imageSize(int width, int height);

  // One moving frame of a width x height image (both even) of the scene from its camera:
  // traces this frame's quarter with the renderer and resolves it against the history (of
  // any size), which it then replaces.
  void frame(Renderer& renderer, const Scene& scene, int width, int height);
  // Forget the history (a jump of the camera, a new scene): the next frame interpolates.
  void reset();

  // The last resolved frame: RGB linear radiance; alpha the distance of each pixel's
  // surface, metres (-1 for the sky, -2 where interpolated), not a sample count.
  unsigned texture() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace terra
