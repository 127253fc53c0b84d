// The terrain surface: one bilinear patch per heightmap cell. This file is the single
// definition of that surface. It is compiled twice: as GLSL in the terrain shaders
// (real = float) and as C++ in src/terrain/reference.cpp (real = double, glm types), so
// the exact CPU reference and the GPU march intersect the same function.
// Keep it in the common subset of GLSL and C++: no out parameters, no swizzle writes,
// only abs/sqrt/min/max on scalars.
//
#ifndef TM_FN
#define TM_FN  // GLSL has no inline; surface.h defines it as inline for C++
#endif

// Corner heights h = (h00, h10, h01, h11): h00 at the cell's (u=0, v=0) corner, h10 at
// u=1 (the +x neighbour), h01 at v=1 (the +z neighbour).

// Height of the patch at cell-local (u, v) in [0,1]^2.
TM_FN real patchHeight(vec4 h, vec2 uv) {
  real k = h.x - h.y - h.z + h.w;
  return h.x + (h.y - h.x) * uv.x + (h.z - h.x) * uv.y + k * uv.x * uv.y;
}

// (dh/du, dh/dv) of the patch at (u, v).
TM_FN vec2 patchGradient(vec4 h, vec2 uv) {
  real k = h.x - h.y - h.z + h.w;
  return vec2((h.y - h.x) + k * uv.y, (h.z - h.x) + k * uv.x);
}

// Sentinel returned by patchFirstHit when the ray does not reach the surface.
TM_FN real patchMiss() { return -1.0; }

// The ray, in cell-local terms: at parameter s (metres along the ray from the segment's
// start) it is at uv0 + duvds * s with height y0 + dyds * s. Returns the smallest s in
// [0, sLen] at which the ray is on or below the patch, or patchMiss().
// Along the ray the patch height is a quadratic in s (the bilinear term makes it so), so
// f(s) = patch(s) - y(s) = A s^2 + B s + C and the answer is its first root.
TM_FN real patchFirstHit(vec4 h, vec2 uv0, vec2 duvds, real y0, real dyds, real sLen) {
  real k = h.x - h.y - h.z + h.w;
  real e1 = h.y - h.x;
  real e2 = h.z - h.x;
  real C = patchHeight(h, uv0) - y0;
  if (C >= 0.0) return 0.0;
  real A = k * duvds.x * duvds.y;
  real B = e1 * duvds.x + e2 * duvds.y + k * (uv0.x * duvds.y + uv0.y * duvds.x) - dyds;
  real fEnd = C + sLen * (B + sLen * A);
  real best = patchMiss();
  // |A| s^2 negligible against |B| s over the segment: the function is linear.
  if (abs(A) * sLen <= 1e-7 * abs(B)) {
    if (B > 0.0) best = -C / B;
  } else {
    real disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      // Numerically stable pair of roots (no cancellation in q).
      real sq = sqrt(disc);
      real q = B >= 0.0 ? -0.5 * (B + sq) : -0.5 * (B - sq);
      real r1 = q / A;
      real r2 = q != 0.0 ? C / q : r1;
      real lo = min(r1, r2);
      real hi = max(r1, r2);
      best = lo >= 0.0 ? lo : (hi >= 0.0 ? hi : patchMiss());
    }
  }
  if (best >= 0.0 && best <= sLen) return best;
  // Rounding can lose a root that the end values prove exists: fall back to the chord.
  if (fEnd >= 0.0) return sLen * (-C / (fEnd - C));
  return patchMiss();
}
