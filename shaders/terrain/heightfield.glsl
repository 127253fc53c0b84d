// GPU access to the heightfield: the R32F sample texture, the RG32F cone map, the max-mip
// pyramid, the RG16F shading slopes, the RGB16F material masks, and the R32F sun shadow
// map.
// The bilinear surface itself is computed by hand in float (surface.glsl) from the
// four corner samples that one textureGather returns, so it is the same function the
// CPU reference evaluates, whatever the hardware's filter precision.
#define real float
#include "terrain/surface.glsl"
#undef real

layout(binding = kUnitHeights) uniform sampler2D uHeights;  // samples, row z = texture row
layout(binding = kUnitCones) uniform sampler2D uCones;    // per cell: (cone ratio, apex height), sample units
layout(binding = kUnitMaxMip) uniform sampler2D uMaxMip;  // level L, node n: highest corner of cells n * 2^L ... (n + 1) * 2^L - 1, sample units
layout(binding = kUnitSlopes) uniform sampler2D uSlopes;  // per sample: (dh/dx, dh/dz), metres per metre, mipmapped
layout(binding = kUnitMasks) uniform sampler2D uMasks;    // per sample: (curvature, flow, sky visibility), terrain/masks.h, mipmapped
#if defined(HAS_SHADOW_MAP)
layout(binding = kUnitSunShadow) uniform sampler2D uSunShadow;  // per sample: L of terrain/sun_shadow.h, sample units
#endif

ivec2 cellAt(vec2 xz) {
  vec2 g = floor((xz - terrainGrid.xy) / terrainGrid.zw);
  return clamp(ivec2(g), ivec2(0), terrainSize.zw - 1);
}

// The four per-sample values (v00, v10, v01, v11) at the corners of cell c of a texture
// of the heightfield's samples.
vec4 gatherCorners(sampler2D samples, ivec2 c) {
  // The gather footprint at the shared corner of texels c and c+1 is exactly those four
  // texels: the sample point sits half a texel from every footprint boundary.
  vec4 g = textureGather(samples, (vec2(c) + 1.0) / vec2(terrainSize.xy), 0);
  // Gather order: (i0,j1), (i1,j1), (i1,j0), (i0,j0).
  return vec4(g.w, g.z, g.x, g.y);
}

// Corner heights (h00, h10, h01, h11) of cell c, camera-relative metres.
vec4 cellCorners(ivec2 c) { return gatherCorners(uHeights, c) * terrainMax.w + terrainMin.w; }

float terrainHeightAt(vec2 xz) {
  ivec2 c = cellAt(xz);
  vec2 uv = clamp((xz - terrainGrid.xy) / terrainGrid.zw - vec2(c), 0.0, 1.0);
  return patchHeight(cellCorners(c), uv);
}

vec3 terrainNormal(ivec2 c, vec2 uv) {
  vec2 g = patchGradient(cellCorners(c), uv);
  return normalize(vec3(-g.x / terrainGrid.z, 1.0, -g.y / terrainGrid.w));
}

// The shading normal, from the surface's slope at the samples (sampleSlopes in
// src/terrain/heightfield.h: central differences), reconstructed by the uniform cubic
// B-spline, which is C2 across cells where the patches' own gradients jump and smooths
// the staircase of quantized DEMs, in four bilinear taps (Sigg & Hadwiger, GPU Gems 2
// ch. 20). Where the pixel's footprint spans more than a sample, the slopes' mip chain
// (their mean over the footprint) takes over, trilinear, so normals never alias.
// Geometry (hits, shadows) still uses the exact patch.
// c, uv: the hit's cell and cell-local position; gridDx, gridDy: the footprint's
// extent per pixel in samples (0 for rays without a screen footprint).
vec3 terrainShadingNormal(ivec2 c, vec2 uv, vec2 gridDx, vec2 gridDy) {
  vec2 size = vec2(terrainSize.xy);
  vec2 s = vec2(c) + uv;  // in samples: sample k is texel k's centre, k + 0.5
  vec2 i = floor(s), f = s - i;
  vec2 f2 = f * f, f3 = f2 * f;
  vec2 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0;
  vec2 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
  vec2 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0;
  vec2 w3 = f3 / 6.0;
  vec2 g0 = w0 + w1, g1 = w2 + w3;
  vec2 p0 = (i - 1.0 + w1 / g0 + 0.5) / size;  // the two bilinear taps per axis
  vec2 p1 = (i + 1.0 + w3 / g1 + 0.5) / size;
  vec2 bspline = g0.y * (g0.x * textureLod(uSlopes, p0, 0.0).rg + g1.x * textureLod(uSlopes, vec2(p1.x, p0.y), 0.0).rg) +
                 g1.y * (g0.x * textureLod(uSlopes, vec2(p0.x, p1.y), 0.0).rg + g1.x * textureLod(uSlopes, p1, 0.0).rg);
  vec2 filtered = textureGrad(uSlopes, (s + 0.5) / size, gridDx / size, gridDy / size).rg;
  float footprint = max(length(gridDx), length(gridDy));
  vec2 slope = mix(bspline, filtered, clamp(footprint - 1.0, 0.0, 1.0));
  return normalize(vec3(-slope.x, 1.0, -slope.y));
}

// The terrain's shadow of the sun at o from the baked height map (terrain/sun_shadow.h):
// shadowed below L, interpolated bilinearly by hand as sunShadowHeight does on the CPU.
// overMap is false where o lies beyond the map's x,z rectangle (or there is no map), and
// the caller traces a ray instead.
bool sunShadowedByMap(vec3 o, out bool overMap) {
#if defined(HAS_SHADOW_MAP)
  if (!ON_SHADOW_MAP) {
    overMap = false;
    return false;
  }
  vec2 g = (o.xz - terrainGrid.xy) / terrainGrid.zw;
  overMap = all(greaterThanEqual(g, vec2(0.0))) && all(lessThanEqual(g, vec2(terrainSize.zw)));
  ivec2 c = min(ivec2(g), terrainSize.zw - 1);
  vec2 f = clamp(g - vec2(c), 0.0, 1.0);
  vec4 l = gatherCorners(uSunShadow, c);
  // Weights that sum to 1, not the patch's expanded form: a never-lit 3e38 beside a
  // finite L would overflow its cross term.
  float v = mix(mix(l.x, l.y, f.x), mix(l.z, l.w, f.x), f.y);
  return overMap && o.y < v * terrainMax.w + terrainMin.w;
#else
  overMap = false;
  return false;
#endif
}
