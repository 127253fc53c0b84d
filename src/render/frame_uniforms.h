// C++ side of the Frame uniform block (shaders/common/frame.glsl). std140: each member
// is a 16-byte vec4/ivec4, so offsets are 16 * index in both languages; the asserts
// below pin them so that a reordering on one side fails to compile.
#pragma once

#include <cstddef>
#include <glm/glm.hpp>

namespace terra {

struct alignas(16) FrameUniforms {
  glm::vec4 camRight;      // xyz unit; w = tan(fovY/2) * aspect
  glm::vec4 camUp;         // xyz unit; w = tan(fovY/2)
  glm::vec4 camForward;    // xyz unit; w = camera world height, metres
  glm::vec4 viewport;      // image size, pixels; sub-pixel jitter
  glm::vec4 terrainMin;    // camera-relative box min, metres; w = height of sample value 0
  glm::vec4 terrainMax;    // camera-relative box max, metres; w = metres per unit sample value
  glm::vec4 terrainGrid;   // x,z of sample (0,0), camera-relative metres; cell size x,z, metres
  glm::vec4 terrainCone;   // x = metres horizontal per (ratio * metre vertical); y = cone map bound
  glm::ivec4 terrainSize;  // samples x,z; cells x,z
  glm::ivec4 march;        // primary budget, sample index, shadow budget, unused
  glm::vec4 sunDirection;  // xyz unit towards the sun; w = cos(angular radius)
  glm::vec4 sunRadiance;   // rgb irradiance; w = disc radiance per unit irradiance, 1/sr
  glm::vec4 fogParams;     // density at camera height, 1/m; height falloff, 1/m
  glm::vec4 fogColour;     // rgb radiance
  glm::vec4 terrainAlbedo;  // rgb constant albedo; w = 1 when the scene fixes it
  glm::vec4 materialFrame;  // 1 / tile size (1/m); camera position modulo 256 tiles (metres)
};

static_assert(sizeof(glm::vec4) == 16 && sizeof(glm::ivec4) == 16);
static_assert(offsetof(FrameUniforms, camRight) == 0);
static_assert(offsetof(FrameUniforms, viewport) == 3 * 16);
static_assert(offsetof(FrameUniforms, terrainSize) == 8 * 16);
static_assert(offsetof(FrameUniforms, march) == 9 * 16);
static_assert(offsetof(FrameUniforms, sunDirection) == 10 * 16);
static_assert(offsetof(FrameUniforms, fogColour) == 13 * 16);
static_assert(offsetof(FrameUniforms, terrainAlbedo) == 14 * 16);
static_assert(offsetof(FrameUniforms, materialFrame) == 15 * 16);
static_assert(sizeof(FrameUniforms) == 16 * 16);

// The Sky block (shaders/sky/cubemap.glsl), std140: an array of vec4 has a 16-byte
// stride, as here.
struct alignas(16) SkyUniforms {
  glm::vec4 sh[9];     // rgb: irradiance/pi coefficients in the sky's frame
  glm::vec4 params;    // intensity, draw sun disc (0/1), specular mip count, unused
  glm::vec4 rotation;  // cos, sin of the sky's rotation about +y
};
static_assert(offsetof(SkyUniforms, params) == 9 * 16);
static_assert(offsetof(SkyUniforms, rotation) == 10 * 16);
static_assert(sizeof(SkyUniforms) == 11 * 16);

}  // namespace terra

namespace terra {

inline constexpr int kMaxSdfMaterials = 16;

// One SDF object (shaders/sdf/scene.glsl), std140, eight vec4s.
struct alignas(16) SdfObjectUniform {
  glm::vec4 positionScale;      // xyz camera-relative position, metres; w = scale
  glm::vec4 localFromWorld[3];  // rows of the rotation taking world directions to local
  glm::vec4 params;             // type-specific a, b, c (see SdfObjectDesc), fractal iterations
  glm::vec4 halfSize;           // box and round box: half extents; w unused
  glm::ivec4 info;              // type, op, material, unused
  glm::vec4 extra;              // blend radius, bounding radius (world metres), unused, unused
};
static_assert(sizeof(SdfObjectUniform) == 8 * 16);

// The Objects block, std140.
struct alignas(16) ObjectUniforms {
  glm::ivec4 count;  // x = number of objects
  SdfObjectUniform objects[32];
  glm::vec4 materialAlbedo[kMaxSdfMaterials];    // rgb albedo / F0; w = roughness
  glm::vec4 materialEmission[kMaxSdfMaterials];  // rgb emission; w = type (0 diffuse, 1 metal, 2
                                                 // emissive)
};
static_assert(offsetof(ObjectUniforms, objects) == 16);
static_assert(offsetof(ObjectUniforms, materialAlbedo) == 16 + 32 * 128);
static_assert(sizeof(ObjectUniforms) == 16 + 32 * 128 + 2 * 16 * 16);

}  // namespace terra
