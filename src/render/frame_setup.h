// Fills the Frame uniform block from a scene: camera-relative coordinates are formed
// here in double, so that only small differences ever reach the shader's floats.
#pragma once

#include <glm/glm.hpp>

#include "render/camera.h"
#include "render/frame_uniforms.h"
#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

inline constexpr double kSunAngularRadiusDeg = 0.27;  // degrees, the sun's apparent radius

// Sub-pixel offset of sample k in [0,1)^2: the pixel centre first, then the R2
// low-discrepancy sequence (Roberts 2018), so any prefix of samples is well spread.
glm::dvec2 sampleJitter(int k);

// The terrain march's step budget: render.steps when given, else the method's default:
// pom 256 and linear 1024 (they trade steps for error); for the exact methods, enough
// to finish any ray on any map. A cone step always leaves the cell it starts in, and a
// straight ray crosses at most cells x + cells z + 1 cells (twice that, for a step
// that rounding puts back on a border); the max-mip traversal spends one step per node
// it enters, and a straight ray enters at most 2 (cells x + cells z) + 2 (levels + 1)
// nodes over all the levels together. Cone hands a ray that is still going after
// kConeStepsBeforeHierarchy steps to the hierarchy: those steps, then the hierarchy's.
int marchBudget(const Scene& scene, const Heightfield& hf);

// The square of ground that the clouds' shadow map covers: world x, z of its centre,
// its side (twice the terrain's diagonal, and at least four of the largest clouds), and
// its texels a side.
struct CloudShadowSquare {
  glm::dvec2 centre{0.0};
  double sideMetres = 0.0;
  int texels = 0;
};
CloudShadowSquare cloudShadowSquare(const Scene& scene, const TerrainFrame& frame);

// Which pixels of a width x height image a draw traces: with stride 2 (the viewer's
// interleaved quarter frames, render/reprojection.h) the draw is (width / 2) x
// (height / 2) and its pixel (i, j) traces image pixel (2i + offset.x, 2j + offset.y).
struct PixelGrid {
  int stride = 1;
  glm::ivec2 offset{0};
};

// width, height: the image's size, whatever part of it the grid draws.
FrameUniforms makeFrameUniforms(const Scene& scene, const CameraBasis& camera,
                                const Heightfield& hf, const TerrainFrame& frame, int width,
                                int height, int sampleIndex, const PixelGrid& grid = {});

// The Objects block: SDF objects camera-relative, and their materials.
ObjectUniforms makeObjectUniforms(const Scene& scene, const CameraBasis& camera);

// The Lights block: point and spot lights, camera-relative.
LightUniforms makeLightUniforms(const Scene& scene, const CameraBasis& camera);

}  // namespace terra
