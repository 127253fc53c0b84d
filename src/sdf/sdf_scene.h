// A scene's SDF objects on the CPU: the same distance functions as the shader (sdf.h),
// per-object bounds, and placement on the terrain.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

// Levels (Menger) or iterations of a fractal object: its own, or the type's default.
int fractalIterations(const SdfObjectDesc& o);

// A round box's edge radius, as its shape uses it: at most half its smallest extent.
double roundBoxRounding(const SdfObjectDesc& o);

// What the shader's copyDistance (shaders/sdf/scene.glsl) reads as (a, b, c, iterations)
// for each type: radius (torus: ring radius; round box: rounding), height (torus: tube
// radius), top radius, and the fractal's iterations.
glm::dvec4 shaderShapeParams(const SdfObjectDesc& o);

// Local-from-world rotation of an object (the inverse of yaw * pitch * roll).
glm::dmat3 objectLocalFromWorld(const SdfObjectDesc& o);

// Distance from world point p to object o alone (all its copies), metres.
double objectDistance(const SdfObjectDesc& o, const glm::dvec3& p);

// Half extents of a box about one copy's centre, in its local frame before scale, that
// holds the shape: its distance is a cheap lower bound of the shape's.
glm::dvec3 objectLocalHalfExtent(const SdfObjectDesc& o);

// Half extents, metres, of a world-axis-aligned box about one copy's centre that holds
// the rotated, scaled shape.
glm::dvec3 objectExtentMetres(const SdfObjectDesc& o);

// Radius of a sphere about the object's position that contains it (all copies), metres.
double objectBoundRadius(const SdfObjectDesc& o);

// Objects combine in groups: a union object opens a group, and each following object
// whose op is not union acts on that group only. The scene is the union of its groups.
struct SdfGroup {
  int first = 0, end = 0;  // object indices [first, end)
  glm::dvec3 centre{0.0};  // bounding sphere of the group's shape, metres
  double radius = 0.0;
  glm::dvec3 boxMin{0.0}, boxMax{0.0};  // a tighter world-axis-aligned box around it
};
std::vector<SdfGroup> sdfGroups(const std::vector<SdfObjectDesc>& objects);

// The scene's distance and the material of its nearest surface: the CPU reference of
// shaders/sdf/scene.glsl, in double.
struct SdfSample {
  double distance = 1e30;  // metres
  int material = 0;
};
// One group alone.
SdfSample groupSample(const std::vector<SdfObjectDesc>& objects, const SdfGroup& group,
                      const glm::dvec3& p);
SdfSample sceneSample(const std::vector<SdfObjectDesc>& objects,
                      const std::vector<SdfGroup>& groups, const glm::dvec3& p);
double sceneDistance(const std::vector<SdfObjectDesc>& objects, const glm::dvec3& p);

// Checks that need the shapes' extents, so that the scene reader cannot make them:
// repetition whose copies would overlap (each copy is evaluated with its nearest
// neighbours only, which is exact when no copy reaches into a neighbour's cell). Throws
// InputError naming the file or --set and the key.
void validateObjects(const Scene& scene);

// Moves every on_ground object vertically so that its lowest point touches the surface
// at its x, z (a repeated object: the lowest ground under any copy, so that none
// floats), and lifts every on_ground light by the surface height at its x, z. A group's
// other members that are not on_ground themselves move by as much as its first object.
void placeOnGround(Scene& scene, const Heightfield& hf, const TerrainFrame& frame);

}  // namespace terra
