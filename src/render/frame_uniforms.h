// The uniform blocks, C++ side, and the one place each field is documented: Frame
// (shaders/common/frame.glsl), Sky (sky/cubemap.glsl), Objects (sdf/scene.glsl) and
// Lights (lighting/lights.glsl). std140: every member is a 16-byte vec4/ivec4 or an
// array of them (16-byte stride), so offsets are multiples of 16 in both languages; the
// asserts pin them, and the renderer checks each block's size against the driver's when
// it first uses a program. All positions are camera-relative metres. Components marked
// "padding" are not read.
#pragma once

#include <cstddef>
#include <glm/glm.hpp>

#include "core/ids.h"

namespace terra {

struct alignas(16) FrameUniforms {
  glm::vec4 camRight;        // xyz unit; w = tan(fovY/2) * aspect
  glm::vec4 camUp;           // xyz unit; w = tan(fovY/2)
  glm::vec4 camForward;      // xyz unit; w padding
  glm::vec4 viewport;        // xy = image size, pixels; zw = sub-pixel jitter in [0, 1)
  glm::vec4 terrainMin;      // xyz = bounding box min; w = height of sample value 0
  glm::vec4 terrainMax;      // xyz = bounding box max; w = metres per unit sample value
  glm::vec4 terrainGrid;     // xy = x,z of sample (0,0); zw = cell size along x,z, metres
  glm::vec4 terrainCone;     // x = metres horizontal per (cone ratio * metre vertical); y padding;
                             // z = relaxed_binary's bisections; w padding
  glm::ivec4 terrainSize;    // xy = samples along x,z; zw = cells along x,z
  glm::ivec4 march;          // x = primary step budget; y = sample index; z = secondary
                             // (shadow, bounce) step budget; w = max bounces
  glm::vec4 sunDirection;    // xyz unit, towards the sun; w = cos(angular radius)
  glm::vec4 sunRadiance;     // rgb = irradiance at normal incidence; w = disc radiance per
                             // unit irradiance, 1/sr
  glm::vec4 fogParams;       // x = log of the density at camera height (density in 1/m);
                             // y = height falloff, 1/m; zw padding
  glm::vec4 fogColour;       // rgb in-scattered radiance; w padding
  glm::vec4 terrainAlbedo;   // rgb constant albedo; w = 1 when the scene fixes it (else the
                             // slope/height palette)
  glm::vec4 materialFrame;   // x = 1 / texture tile size, 1/m; yzw = camera world position
                             // modulo 256 tiles, metres
  glm::vec4 shadowParams;    // x = sharpness k of the sun's soft object shadows,
                             // 1 / tan(angular radius); yzw padding
  glm::ivec4 terrainLevels;  // x = top level of the max-mip pyramid (its 1x1 node); yzw padding
  glm::vec4 terrainLayers;   // x = the colour map's weight over the palette, [0, 1]; y = the
                             // micro-relief's slope (terrain.materials.detail); z = the
                             // strength of the patches and streaks of colour, [0, 1]
                             // (terrain.materials.colour_variation); w padding
  glm::vec4 waterLevel;      // x = the water plane's height; yzw = the water's absorption per
                             // channel, 1/m
  glm::vec4 waterColour;     // rgb = albedo of the water body's scattering; w = wave slope
                             // strength (0: a mirror)
  glm::vec4 airScattering;   // rgb = Rayleigh scattering at sea level, 1/m; w = Mie
                             // extinction at sea level, 1/m (both times atmosphere.density)
  glm::vec4 airHeights;      // x = log of the Rayleigh density at the eye relative to sea
                             // level; y = 1 / its scale height, 1/m; zw = the same for Mie
  glm::vec4 materialRules;   // terrain.materials: x = snow line, fraction of the height
                             // range; y = strata, z = wetness, w = scree strengths, [0, 1]
  // Vegetation (terrain.scatter; shaders/terrain/scatter.glsl), per layer:
  glm::ivec4 scatterCount;  // x = layers; yzw padding
  glm::vec4 scatterView;    // x = distance traced from the eye, metres; y = the most a
                            // crown rises over the ground below it, metres; zw padding
  glm::vec4 scatterShape[ids::kMaxScatterLayers];      // spacing, density, height, crown width (m)
  glm::vec4 scatterLook[ids::kMaxScatterLayers];       // rgb = foliage albedo; w = size variation
  glm::vec4 scatterGround[ids::kMaxScatterLayers];     // x = max slope, m/m; y, z = altitude band,
                                                       // camera-relative metres; w = kind (kTree*)
  glm::ivec4 scatterEyeCell[ids::kMaxScatterLayers];   // xy = the eye's cell; z = seed; w padding
  glm::vec4 scatterEyeOffset[ids::kMaxScatterLayers];  // xy = the eye's x, z from its cell's low
                                                       // corner, metres; zw padding
  // The clouds' shadow map (sky/clouds.h; sky/cloud_shadow.glsl): xy = the camera-relative
  // x, z of its square's low corner, metres; z = 1 / its side, 1/m; w = the layer's base,
  // camera-relative metres.
  glm::vec4 cloudShadowFrame;
  // x = the layer's thickness, metres; y = the least sine of the sun's elevation the map
  // was baked for; z = the map's mip level per log2 of metres from the eye (a pixel's
  // footprint per metre over a texel); w padding.
  glm::vec4 cloudShadowLayer;
  // x = the scene's features (render/features.h), which the uber program switches by.
  glm::uvec4 frameFeatures;
  // Which image pixels the draw traces (PixelGrid, render/frame_setup.h): x = image pixels
  // per drawn pixel along each axis (1, or 2 for the viewer's interleaved quarter frames);
  // yz = the traced pixel's place in each x by x block; w padding.
  glm::vec4 pixelGrid;
  // The trees' table (HAS_SCATTER_TABLE; terrain/scatter.h ScatterTable), per layer: xy =
  // the texel of the eye's cell (which may lie off the table); zw = the layer's cells.
  glm::ivec4 scatterTable[ids::kMaxScatterLayers];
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
static_assert(offsetof(FrameUniforms, terrainLevels) == 17 * 16);
static_assert(offsetof(FrameUniforms, terrainLayers) == 18 * 16);
static_assert(offsetof(FrameUniforms, waterColour) == 20 * 16);
static_assert(offsetof(FrameUniforms, airHeights) == 22 * 16);
static_assert(offsetof(FrameUniforms, materialRules) == 23 * 16);
static_assert(offsetof(FrameUniforms, scatterCount) == 24 * 16);
static_assert(offsetof(FrameUniforms, scatterShape) == 26 * 16);
static_assert(offsetof(FrameUniforms, scatterEyeCell) == 32 * 16);
static_assert(offsetof(FrameUniforms, cloudShadowFrame) == 36 * 16);
static_assert(offsetof(FrameUniforms, frameFeatures) == 38 * 16);
static_assert(offsetof(FrameUniforms, pixelGrid) == 39 * 16);
static_assert(offsetof(FrameUniforms, scatterTable) == 40 * 16);
static_assert(sizeof(FrameUniforms) == (40 + ids::kMaxScatterLayers) * 16);

struct alignas(16) SkyUniforms {
  glm::vec4 sh[9];     // rgb: irradiance/pi SH9 coefficients in the sky's frame; w padding
  glm::vec4 params;    // x = intensity; y = the sun disc's visibility (0 = not drawn); z = specular
                       // mip count; w padding
  glm::vec4 rotation;  // x = cos, y = sin of the sky's rotation about +y; zw padding
};
static_assert(offsetof(SkyUniforms, params) == 9 * 16);
static_assert(offsetof(SkyUniforms, rotation) == 10 * 16);
static_assert(sizeof(SkyUniforms) == 11 * 16);

inline constexpr int kMaxSdfMaterials = ids::kMaxSdfMaterials;

// One SDF object, twelve vec4s.
struct alignas(16) SdfObjectUniform {
  glm::vec4 positionScale;      // xyz = position; w = scale
  glm::vec4 localFromWorld[3];  // rows of the rotation taking world directions to local
  glm::vec4 shape;              // (a, b, c, iterations): see shaderShapeParams (sdf_scene.h)
  glm::vec4 halfSize;           // box and round box: half extents, local metres; w padding
  glm::ivec4 ids;               // x = type (ids::kSdf*), y = op (ids::kOp*), z = material;
                                // w padding
  glm::vec4 blendBound;         // x = blend radius of a smooth op, metres; y = radius of a
                                // sphere about the position holding every copy, metres;
                                // zw padding
  glm::vec4 repeatSpacing;      // metres between copies along x, y, z; w padding
  glm::vec4 repeatCount;        // copies along x, y, z; w = 1 if repeated at all
  glm::vec4 localBound;         // half extents of a local box holding one copy; w padding
  glm::vec4 copyExtent;         // half extents of a world-axis box about one copy's centre
                                // holding the copy, metres; w padding
};
static_assert(sizeof(SdfObjectUniform) == 12 * 16);

struct alignas(16) ObjectUniforms {
  glm::ivec4 count;                            // x = objects, y = groups; zw padding
  glm::vec4 sceneBoxMin, sceneBoxMax;          // box around every group; w padding
  glm::vec4 groupBoxMin[ids::kMaxSdfObjects];  // box around each group; w padding
  glm::vec4 groupBoxMax[ids::kMaxSdfObjects];
  glm::ivec4 groupRange[ids::kMaxSdfObjects];  // x = first object, y = one past the last
  SdfObjectUniform objects[ids::kMaxSdfObjects];
  glm::vec4 materialAlbedo[kMaxSdfMaterials];    // rgb = albedo, metal F0 or glass tint;
                                                 // w = roughness, or glass's index of refraction
  glm::vec4 materialEmission[kMaxSdfMaterials];  // rgb = emitted radiance; w padding
  glm::ivec4 materialIds[kMaxSdfMaterials];      // x = type (ids::kMaterial*), y = texture
                                                 // (ids::kTexture*); zw padding
  glm::vec4 materialTexture[kMaxSdfMaterials];   // x = texture tiles per metre, 1/m; yzw padding
};
static_assert(offsetof(ObjectUniforms, groupBoxMin) == 48);
static_assert(offsetof(ObjectUniforms, groupRange) == 48 + 2 * 32 * 16);
static_assert(offsetof(ObjectUniforms, objects) == 48 + 3 * 32 * 16);
static_assert(offsetof(ObjectUniforms, materialAlbedo) == 48 + 3 * 32 * 16 + 32 * 192);
static_assert(sizeof(ObjectUniforms) == 48 + 3 * 32 * 16 + 32 * 192 + 4 * 16 * 16);

struct alignas(16) LightUniforms {
  glm::ivec4 count;                            // x = number of lights; yzw padding
  glm::vec4 positionRange[ids::kMaxLights];    // xyz = position; w = range, metres
  glm::vec4 intensity[ids::kMaxLights];        // rgb = colour x intensity; w = emitter radius, m
  glm::vec4 spotDirection[ids::kMaxLights];    // xyz = unit axis; w padding
  glm::vec4 spotScaleOffset[ids::kMaxLights];  // cone fall-off clamp(cos * x + y, 0, 1)^2:
                                               // x = 1 / (cos inner - cos outer),
                                               // y = -cos outer * x; zw padding
};
static_assert(offsetof(LightUniforms, positionRange) == 16);
static_assert(offsetof(LightUniforms, spotScaleOffset) == 16 + 3 * ids::kMaxLights * 16);
static_assert(sizeof(LightUniforms) == 16 + 4 * ids::kMaxLights * 16);

}  // namespace terra
