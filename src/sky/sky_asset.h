// A scene's sky, ready for the renderer: whatever the scene names (procedural, gradient,
// a cubemap in any layout) as one linear cubemap with its SH9 irradiance. Loading a sky
// never changes the shader: every kind is the same cubemap to the GPU.
#pragma once

#include <string>

#include "scene/scene.h"
#include "sky/cubemap.h"

namespace terra {

struct SkyAsset {
  Cubemap cube;
  SH9 sh;  // projected in the sky's own frame (before sky.rotation)
  bool drawSunDisc = true;
  std::string source;  // file or "procedural"/"gradient"
  uint64_t hash = 0;
  double loadMs = 0.0;
};

// Throws InputError naming the file for a missing or unreadable sky. When the scene's
// sun.direction is "auto", sets it from the brightest region of the sky.
SkyAsset loadSkyAsset(Scene& scene);

// A world direction expressed in the sky's frame (undoing sky.rotation about +y).
glm::dvec3 skyFrameFromWorld(const Scene& scene, const glm::dvec3& d);
glm::dvec3 worldFromSkyFrame(const Scene& scene, const glm::dvec3& d);

}  // namespace terra
