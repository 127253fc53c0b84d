// C++ (double precision) instance of shaders/terrain/scatter.glsl, where the vegetation of
// terrain.scatter stands, and the exact reference for rays against it: the same cells
// walked as shaders/terrain/trees.glsl walks them, from the ray's start, each tree's crown
// (a quadric) and trunk (a cylinder) solved in double.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

namespace scatter {
using real = double;
using uint = uint32_t;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using vec4 = glm::dvec4;
using glm::abs;
using glm::clamp;
using glm::dot;
using glm::max;
using glm::min;
using glm::sqrt;

#define TM_FN inline
#include "../../shaders/common/hash.glsl"
#include "../../shaders/terrain/scatter.glsl"
#undef TM_FN
}  // namespace scatter

struct TreeCrown {
  glm::dvec3 centre, radii;  // world metres
};

// The crown of cell (i, j) of a layer (cells of layer.spacingMetres, world-aligned), or
// none: no tree drawn there, off the map, under waterLevel or on unsuitable ground.
std::optional<TreeCrown> treeInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                    const TerrainFrame& frame, std::optional<double> waterLevel,
                                    int i, int j);

struct TreeRayHit {
  bool hit = false;
  double t = 0.0;  // metres along the (unit) direction
  int layer = -1;
  TreeCrown crown;
};

// The nearest tree (crown or trunk) of the terrain's layers on the ray with t in [0, tMax].
TreeRayHit intersectTreesReference(const TerrainDesc& terrain, const Heightfield& hf,
                                   const TerrainFrame& frame, const glm::dvec3& origin,
                                   const glm::dvec3& dir, double tMax);

}  // namespace terra
