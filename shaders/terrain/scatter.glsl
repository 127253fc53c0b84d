// Vegetation scattered on the terrain (terrain.scatter): per-cell jittered domain
// repetition, as in Quilez's "Rainforest", but traced exactly: each cell of a layer's
// world-aligned grid holds at most one tree, a crown (a cone or an ellipsoid) on a trunk
// standing on the ground at its jittered centre, kept inside its cell, so a ray meets only the trees of the
// cells it crosses and solves each one's quadric in closed form. This file is the single
// definition of where the trees are and what they are. It is compiled twice: as GLSL in
// the terrain shaders (real = float) and as C++ in src/terrain/scatter.h (real =
// double, glm types), so the CPU reference and the GPU place the same trees.
// Keep it in the common subset of GLSL and C++: no out parameters, no swizzle writes.
// It draws from common/hash.glsl's pcgHash, which the includer brings in first.
#ifndef TM_FN
#define TM_FN
#endif

// The tree of cell (i, j) of a layer (world x, z in [i, i + 1) x [j, j + 1) spacings):
// x, z = its centre within the cell, in cells from the cell's low corner; y = its size,
// a factor of the layer's height and crown; w = its draw in [0, 1): the cell has a tree
// where w < the layer's density times the ground's suitability (scatterSuitability).
// spacing, crownWidth: the layer's, metres. The jitter keeps every crown, at its largest,
// within its cell.
TM_FN vec4 scatterCellTree(int i, int j, uint seed, real spacing, real crownWidth, real variation) {
  uint ui = uint(i), uj = uint(j), s = seed * 4u;
  real maxCrownFraction = 0.5 * crownWidth * (1.0 + variation) / spacing;  // at most 1/2
  real jitter = max(0.0, 1.0 - 2.0 * maxCrownFraction);
  real x = 0.5 + (pcgHash(ui, uj, s + 1u) - 0.5) * jitter;
  real z = 0.5 + (pcgHash(ui, uj, s + 2u) - 0.5) * jitter;
  real size = 1.0 + variation * (2.0 * pcgHash(ui, uj, s + 3u) - 1.0);
  return vec4(x, size, z, pcgHash(ui, uj, s));
}

// The crown's shape by kind (ids kTree*), as fractions of the tree's height: a conifer's
// (0) is a cone whose base is x over the foot and whose apex is y above its base (at the
// tree's top); a broadleaf's (1) an ellipsoid whose centre is x over the foot and whose
// vertical radius is y. A crown is then (centre, radii): the cone's base centre, its
// base radius and height; or the ellipsoid's centre and radii.
TM_FN vec2 scatterCrownShape(int kind) { return kind == 0 ? vec2(0.15, 0.85) : vec2(0.6, 0.37); }

// A tree's crown, for its height and crown width in metres (the layer's times its size):
// x = the height of its centre (an ellipsoid's) or base (a cone's) over the foot; y = its
// horizontal radius; z = its vertical radius (an ellipsoid's) or height (a cone's).
TM_FN vec3 scatterCrown(int kind, real height, real width) {
  vec2 shape = scatterCrownShape(kind);
  return vec3(shape.x * height, 0.5 * width, shape.y * height);
}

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

// The first t >= 0 at which the ray o + t d (d unit) enters the upright cone of base
// centre c, base radius r.x and height r.y (apex at c + (0, r.y, 0)), base disc
// included, or -1. Solved about the ray's closest approach to the apex, so that the
// quadric's terms are of the crown's size however far the eye is.
TM_FN real coneEntry(vec3 o, vec3 d, vec3 c, vec3 r) {
  vec3 apex = c + vec3(0.0, r.y, 0.0);
  real t0 = dot(apex - o, d);
  vec3 p = o + d * t0 - apex;  // the ray's closest point to the apex, from it
  real k2 = (r.x / r.y) * (r.x / r.y);
  // x^2 + z^2 = k2 y^2 with y <= 0 below the apex: a s^2 + 2 b s + e = 0 in s = t - t0.
  real a = d.x * d.x + d.z * d.z - k2 * d.y * d.y;
  real b = p.x * d.x + p.z * d.z - k2 * p.y * d.y;
  real e = p.x * p.x + p.z * p.z - k2 * p.y * p.y;
  real best = -1.0;
  real disc = b * b - a * e;
  if (disc >= 0.0 && abs(a) > 1e-12) {
    real q = sqrt(disc);
    real s1 = (-b - q) / a, s2 = (-b + q) / a;
    real lo = min(s1, s2), hi = max(s1, s2);
    real y1 = p.y + d.y * lo, y2 = p.y + d.y * hi;
    if (y1 <= 0.0 && y1 >= -r.y && t0 + lo >= 0.0) best = t0 + lo;
    else if (y2 <= 0.0 && y2 >= -r.y && t0 + hi >= 0.0) best = t0 + hi;
  }
  // The base disc, seen from below or through it.
  if (d.y != 0.0) {
    real tb = (c.y - o.y) / d.y;
    vec3 q = o + d * tb - c;
    if (tb >= 0.0 && q.x * q.x + q.z * q.z <= r.x * r.x && (best < 0.0 || tb < best)) best = tb;
  }
  // Starting inside: below the apex, above the base, within the radius there.
  vec3 s = o - apex;
  if (s.y <= 0.0 && s.y >= -r.y && s.x * s.x + s.z * s.z <= k2 * s.y * s.y) return 0.0;
  return best;
}

// The crown of a tree of the given kind (scatterCrownShape) first met by the ray, or -1.
TM_FN real crownEntry(int kind, vec3 o, vec3 d, vec3 c, vec3 r) {
  return kind == 0 ? coneEntry(o, d, c, r) : ellipsoidEntry(o, d, c, r);
}

// A tree's trunk, from its crown (c, r as scatterCrown places them): an upright cylinder
// on the crown's axis, x = its radius (1.8% of the tree's height), y = its bottom (sunk
// below the foot, so that sloping ground never shows a gap under it), z = its top, inside
// the crown (0.3 of the height for a conifer, 0.45 for a broadleaf), heights in c's
// frame.
TM_FN vec3 scatterTrunk(int kind, vec3 c, vec3 r) {
  vec2 shape = scatterCrownShape(kind);
  real height = r.y / shape.y;
  real foot = c.y - shape.x * height;
  real radius = 0.018 * height;
  return vec3(radius, foot - 2.0 * radius - 0.5, foot + (kind == 0 ? 0.3 : 0.45) * height);
}

// The first t >= 0 at which the ray o + t d (d unit) meets the side of the upright
// cylinder around the axis through c (trunk = radius, bottom, top), or -1; 0 from inside.
// Solved about the ray's closest approach to the axis, as the crowns are. Its ends lie
// inside the crown and under the ground, so they are not tested.
TM_FN real trunkEntry(vec3 o, vec3 d, vec3 c, vec3 trunk) {
  vec2 oc = vec2(o.x - c.x, o.z - c.z);
  vec2 dxz = vec2(d.x, d.z);
  real r2 = trunk.x * trunk.x;
  if (dot(oc, oc) <= r2 && o.y >= trunk.y && o.y <= trunk.z) return 0.0;
  real a = dot(dxz, dxz);
  if (a < 1e-12) return -1.0;
  real tc = -dot(oc, dxz) / a;
  vec2 q = oc + dxz * tc;
  real h = r2 - dot(q, q);
  if (h < 0.0) return -1.0;
  real t = tc - sqrt(h / a);
  real y = o.y + d.y * t;
  return t >= 0.0 && y >= trunk.y && y <= trunk.z ? t : -1.0;
}

// The tree (crown or trunk) first met by the ray, or -1.
TM_FN real treeEntry(int kind, vec3 o, vec3 d, vec3 c, vec3 r) {
  real crown = crownEntry(kind, o, d, c, r);
  real trunk = trunkEntry(o, d, c, scatterTrunk(kind, c, r));
  return trunk >= 0.0 && (crown < 0.0 || trunk < crown) ? trunk : crown;
}
