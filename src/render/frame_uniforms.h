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
  glm::vec4 shadowParams;   // x = sharpness k of the sun's soft object shadows (1 / tan of
                            // its angular radius); yzw unused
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
static_assert(offsetof(FrameUniforms, shadowParams) == 16 * 16);
static_assert(sizeof(FrameUniforms) == 17 * 16);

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

// One SDF object (shaders/sdf/scene.glsl), std140, eleven vec4s.
struct alignas(16) SdfObjectUniform {
  glm::vec4 positionScale;      // xyz camera-relative position, metres; w = scale
  glm::vec4 localFromWorld[3];  // rows of the rotation taking world directions to local
  glm::vec4 params;             // type-specific a, b, c (see SdfObjectDesc), fractal iterations
  glm::vec4 halfSize;           // box and round box: half extents; w unused
  glm::ivec4 info;              // type, op, material, unused
  glm::vec4 extra;              // blend radius, bounding radius (world metres), unused, unused
  glm::vec4 repeatSpacing;      // metres between copies along x, y, z; w unused
  glm::vec4 repeatCount;        // copies along x, y, z; w = 1 if repeated at all
  glm::vec4 localBound;         // half extents of a local box holding one copy; w unused
};
static_assert(sizeof(SdfObjectUniform) == 11 * 16);

// The Objects block, std140: arrays of vec4/ivec4 have a 16-byte stride, as here.
struct alignas(16) ObjectUniforms {
  glm::ivec4 count;                       // x = objects, y = groups
  glm::vec4 sceneBoxMin, sceneBoxMax;     // camera-relative box around every group
  glm::vec4 groupBoxMin[kMaxSdfObjects];  // camera-relative box around each group (metres)
  glm::vec4 groupBoxMax[kMaxSdfObjects];  // w unused
  glm::ivec4 groupRange[kMaxSdfObjects];  // first object, one past the last
  SdfObjectUniform objects[kMaxSdfObjects];
  glm::vec4 materialAlbedo[kMaxSdfMaterials];    // rgb albedo / F0; w = roughness or ior
  glm::vec4 materialEmission[kMaxSdfMaterials];  // rgb emission; w = type (0 diffuse, 1 metal,
                                                 // 2 emissive, 3 mirror, 4 glass)
  glm::vec4 materialTexture[kMaxSdfMaterials];   // x = texture (0 none, 1 rock, 2 grass, 3 snow),
                                                 // y = 1 / tile size (1/m)
};
static_assert(offsetof(ObjectUniforms, groupBoxMin) == 48);
static_assert(offsetof(ObjectUniforms, groupRange) == 48 + 2 * 32 * 16);
static_assert(offsetof(ObjectUniforms, objects) == 48 + 3 * 32 * 16);
static_assert(offsetof(ObjectUniforms, materialAlbedo) == 48 + 3 * 32 * 16 + 32 * 176);
static_assert(sizeof(ObjectUniforms) == 48 + 3 * 32 * 16 + 32 * 176 + 3 * 16 * 16);

// The Lights block (shaders/lighting/lights.glsl), std140.
struct alignas(16) LightUniforms {
  glm::ivec4 count;                       // x = number of lights
  glm::vec4 positionRange[kMaxLights];    // camera-relative position (metres); w = range (metres)
  glm::vec4 intensity[kMaxLights];        // rgb = colour x intensity; w = emitter radius (metres)
  glm::vec4 spotDirection[kMaxLights];    // unit axis; w unused
  glm::vec4 spotScaleOffset[kMaxLights];  // cone fall-off: x = 1 / (cos inner - cos outer),
                                          // y = -cos outer * x
};
static_assert(offsetof(LightUniforms, positionRange) == 16);
static_assert(offsetof(LightUniforms, spotScaleOffset) == 16 + 3 * kMaxLights * 16);
static_assert(sizeof(LightUniforms) == 16 + 4 * kMaxLights * 16);

}  // namespace terra
