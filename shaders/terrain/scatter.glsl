// Vegetation scattered on the terrain (terrain.scatter): per-cell jittered domain
// repetition, as in Quilez's "Rainforest", but traced exactly: each cell of a layer's
// world-aligned grid holds at most one tree, an ellipsoidal crown standing on the ground
// at its jittered centre, kept inside its cell, so a ray meets only the trees of the
// cells it crosses and solves each one's quadric in closed form. This file is the single
// definition of where the trees are and what they are. It is compiled twice: as GLSL in
// the terrain shaders (real = float) and as C++ in src/terrain/scatter.h (real =
// double, glm types), so the CPU reference and the GPU place the same trees.
// Keep it in the common subset of GLSL and C++: no out parameters, no swizzle writes.
#ifndef TM_FN
#define TM_FN
#endif

// A hash of a cell and a stream (PCG3D; Jarzynski & Olano 2020), to [0, 1).
TM_FN real scatterHash(uint x, uint y, uint z) {
  x = x * 1664525u + 1013904223u;
  y = y * 1664525u + 1013904223u;
  z = z * 1664525u + 1013904223u;
  x += y * z;
  y += z * x;
  z += x * y;
  x ^= x >> 16u;
  y ^= y >> 16u;
  z ^= z >> 16u;
  x += y * z;
  return real(x >> 8u) * (1.0 / 16777216.0);
}

// The tree of cell (i, j) of a layer (world x, z in [i, i + 1) x [j, j + 1) spacings):
// x, z = its centre within the cell, in cells from the cell's low corner; y = its size,
// a factor of the layer's height and crown; w = its draw in [0, 1): the cell has a tree
// where w < the layer's density times the ground's suitability (scatterSuitability).
// maxCrownFraction = the largest crown's radius over the spacing (at most 1/2): the
// jitter keeps every crown within its cell.
TM_FN vec4 scatterCellTree(int i, int j, uint seed, real maxCrownFraction, real variation) {
  uint ui = uint(i), uj = uint(j), s = seed * 4u;
  real jitter = max(0.0, 1.0 - 2.0 * maxCrownFraction);
  real x = 0.5 + (scatterHash(ui, uj, s + 1u) - 0.5) * jitter;
  real z = 0.5 + (scatterHash(ui, uj, s + 2u) - 0.5) * jitter;
  real size = 1.0 + variation * (2.0 * scatterHash(ui, uj, s + 3u) - 1.0);
  return vec4(x, size, z, scatterHash(ui, uj, s));
}

// The crown's shape by kind (ids kTree*): its centre's height over the foot and its
// vertical radius, as fractions of the tree's height.
TM_FN vec2 scatterCrownShape(int kind) { return kind == 0 ? vec2(0.55, 0.45) : vec2(0.6, 0.37); }

// How much the ground at a tree's foot suits it, in [0, 1]: none on slopes steeper than
// maxSlope (metres per metre), fading in over the lower fifth; within the altitude band
// [lo, hi] metres, fading over 10% of its width at either end.
TM_FN real scatterSuitability(real slope, real height, real maxSlope, real lo, real hi) {
  real s = clamp((maxSlope - slope) / max(0.2 * maxSlope, 1e-6), 0.0, 1.0);
  real fade = max(0.1 * (hi - lo), 1e-6);
  return s * clamp((height - lo) / fade, 0.0, 1.0) * clamp((hi - height) / fade, 0.0, 1.0);
}

// The first t >= 0 at which the ray o + t d (d need not be unit) enters the ellipsoid
// of centre c and radii r, or -1: the unit sphere after scaling, solved from the ray's
// closest approach to its centre (whose distance is computed directly, not as the
// difference of two squares far larger than it, which float cannot resolve from afar).
TM_FN real ellipsoidEntry(vec3 o, vec3 d, vec3 c, vec3 r) {
  vec3 oc = (o - c) / r;
  vec3 dd = d / r;
  real a = dot(dd, dd);
  if (dot(oc, oc) <= 1.0) return 0.0;  // starts inside
  real tc = -dot(oc, dd) / a;
  if (tc < 0.0) return -1.0;
  vec3 q = oc + dd * tc;
  real h = 1.0 - dot(q, q);
  if (h < 0.0) return -1.0;
  return tc - sqrt(h / a);
}
