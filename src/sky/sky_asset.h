// A scene's sky, ready for the renderer: whatever the scene names (procedural, gradient,
// a cubemap in any layout) as one linear cubemap with its SH9 irradiance. Loading a sky
// never changes the shader: every kind is the same cubemap to the GPU.
#pragma once

#include <optional>
#include <string>

#include "scene/scene.h"
#include "sky/cubemap.h"

namespace terra {

struct SkyAsset {
  Cubemap cube;
  SH9 sh;  // projected in the sky's own frame (before sky.rotation)
  bool drawSunDisc = true;
  double sunDiscVisibility = 1.0;  // what the clouds let through of the disc, 0 ... 1
  std::string source;              // file or "procedural"/"gradient"
  // The brightest region's direction in the sky's frame, when the scene's sun is "auto"
  // (prepareScene turns it into the world sun direction).
  std::optional<glm::dvec3> foundSunDirection;
  // The sun measured in the image, when the scene's sun.intensity or sun.colour is "auto"
  // (estimateSun; its irradiance before sky.intensity).
  std::optional<SunEstimate> foundSun;
  uint64_t hash = 0;
  double loadMs = 0.0;
};

// Throws InputError naming the file for a missing or unreadable sky, or for an "auto"
// sun without an image sky to find it in. Changes nothing in the scene. A preview (the
// viewer while its sun is dragged) leaves the clouds out and the procedural sky's disk
// cache alone, so that it costs a clear sky's 0.15 s and leaves no entry per position.
SkyAsset loadSkyAsset(const Scene& scene, bool preview = false);

// A world direction expressed in the sky's frame (undoing sky.rotation about +y).
glm::dvec3 skyFrameFromWorld(const Scene& scene, const glm::dvec3& d);
glm::dvec3 worldFromSkyFrame(const Scene& scene, const glm::dvec3& d);

}  // namespace terra
