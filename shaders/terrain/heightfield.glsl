// GPU access to the heightfield: the R32F sample texture and the RG32F cone map.
// The bilinear surface itself is computed by hand in float (surface.glsl) from the
// four corner samples that one textureGather returns, so it is the same function the
// CPU reference evaluates, whatever the hardware's filter precision.
#define real float
#include "terrain/surface.glsl"
#undef real

layout(binding = kUnitHeights) uniform sampler2D uHeights;  // samples, row z = texture row
layout(binding = kUnitCones) uniform sampler2D uCones;    // per cell: (cone ratio, apex height), sample units
layout(binding = kUnitMaxMip) uniform sampler2D uMaxMip;  // level L, node n: highest corner of cells n * 2^L ... (n + 1) * 2^L - 1, sample units

ivec2 cellAt(vec2 xz) {
  vec2 g = floor((xz - terrainGrid.xy) / terrainGrid.zw);
  return clamp(ivec2(g), ivec2(0), terrainSize.zw - 1);
}

// Corner heights (h00, h10, h01, h11) of cell c, camera-relative metres.
vec4 cellCorners(ivec2 c) {
  // The gather footprint at the shared corner of texels c and c+1 is exactly those four
  // texels: the sample point sits half a texel from every footprint boundary.
  vec4 g = textureGather(uHeights, (vec2(c) + 1.0) / vec2(terrainSize.xy), 0);
  // Gather order: (i0,j1), (i1,j1), (i1,j0), (i0,j0).
  return vec4(g.w, g.z, g.x, g.y) * terrainMax.w + terrainMin.w;
}

float terrainHeightAt(vec2 xz) {
  ivec2 c = cellAt(xz);
  vec2 uv = clamp((xz - terrainGrid.xy) / terrainGrid.zw - vec2(c), 0.0, 1.0);
  return patchHeight(cellCorners(c), uv);
}

vec3 terrainNormal(ivec2 c, vec2 uv) {
  vec2 g = patchGradient(cellCorners(c), uv);
  return normalize(vec3(-g.x / terrainGrid.z, 1.0, -g.y / terrainGrid.w));
}

// Sample (i, j) in camera-relative metres, clamped to the map.
float terrainSample(ivec2 ij) {
  ij = clamp(ij, ivec2(0), terrainSize.xy - 1);
  return texelFetch(uHeights, ij, 0).r * terrainMax.w + terrainMin.w;
}

// Unnormalised vertex normal at sample ij: central differences of the samples, which is
// the mean of the gradients of the patches that meet at the vertex.
vec3 terrainVertexNormal(ivec2 ij) {
  ivec2 lo = max(ij - 1, ivec2(0));
  ivec2 hi = min(ij + 1, terrainSize.xy - 1);
  float dhdx = (terrainSample(ivec2(hi.x, ij.y)) - terrainSample(ivec2(lo.x, ij.y))) / (float(hi.x - lo.x) * terrainGrid.z);
  float dhdz = (terrainSample(ivec2(ij.x, hi.y)) - terrainSample(ivec2(ij.x, lo.y))) / (float(hi.y - lo.y) * terrainGrid.w);
  return normalize(vec3(-dhdx, 1.0, -dhdz));
}

// The shading normal: vertex normals interpolated over the patch (Gouraud-style), which
// is continuous across cells where the patch's own gradient is not. Geometry (hits,
// shadows) still uses the exact patch.
vec3 terrainShadingNormal(ivec2 c, vec2 uv) {
  vec3 n00 = terrainVertexNormal(c), n10 = terrainVertexNormal(c + ivec2(1, 0));
  vec3 n01 = terrainVertexNormal(c + ivec2(0, 1)), n11 = terrainVertexNormal(c + ivec2(1, 1));
  return normalize(mix(mix(n00, n10, uv.x), mix(n01, n11, uv.x), uv.y));
}
