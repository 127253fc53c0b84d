// Exact ray-heightfield intersection in double precision: the CPU reference every GPU
// method is measured against. Walks the cells the ray crosses with a 2D DDA
// (Amanatides & Woo 1987) and solves the per-cell quadratic of surface.glsl exactly.
#pragma once

#include <glm/glm.hpp>
#include <limits>

#include "terrain/heightfield.h"

namespace terra {

struct RayHit {
  bool hit = false;
  double t = 0.0;  // metres along the (unit) direction
  int cellX = -1, cellZ = -1;
  glm::dvec2 uv{0.0};  // cell-local position of the hit
  int cellsVisited = 0;
  bool onApron = false;  // on the skirt's apron beyond the map (cellX, cellZ unset)
  bool onClamp = false;  // on the clamped ground beyond the map (terrain.edge = clamp)
  glm::dvec3 clampNormal{0.0, 1.0, 0.0};  // its normal there
};

// Slab test against an axis-aligned box. Returns false for a miss; handles zero
// direction components without dividing by zero.
bool rayBox(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& boxMin,
            const glm::dvec3& boxMax, double& tEnter, double& tExit);

// dir must be unit length. The first point of the ray with t in [tMin, tMax] that is on
// or below the surface; a ray that starts below the surface hits at tMin. With a skirt
// (frame.edge), the apron beyond the map is ground too; with clamp, the border's heights
// continued outwards.
RayHit intersectTerrainReference(const Heightfield& hf, const TerrainFrame& frame,
                                 const glm::dvec3& origin, const glm::dvec3& dir, double tMin = 0.0,
                                 double tMax = std::numeric_limits<double>::infinity());

// The surface normal (unit, y up) at a reference hit, from the patch's own gradient (up on
// the apron).
glm::dvec3 referenceNormal(const Heightfield& hf, const TerrainFrame& frame, const RayHit& hit);

}  // namespace terra
