// A scene's SDF objects on the CPU: the same distance functions as the shader (sdf.h),
// per-object bounds, and placement on the terrain.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

// Levels (Menger) or iterations of a fractal object: its own, or the type's default.
int fractalIterations(const SdfObjectDesc& o);

// Local-from-world rotation of an object (the inverse of yaw * pitch * roll).
glm::dmat3 objectLocalFromWorld(const SdfObjectDesc& o);

// Distance from world point p to object o alone, metres.
double objectDistance(const SdfObjectDesc& o, const glm::dvec3& p);

// Radius of a sphere about the object's position that contains it, metres.
double objectBoundRadius(const SdfObjectDesc& o);

// The whole object list, combined by each object's operator: the CPU reference.
double sceneDistance(const std::vector<SdfObjectDesc>& objects, const glm::dvec3& p);

// Moves every on_ground object vertically so that its lowest point touches the
// surface height at its x, z.
void placeObjectsOnGround(Scene& scene, const Heightfield& hf, const TerrainFrame& frame);

}  // namespace terra
