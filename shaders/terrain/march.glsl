// Ray-terrain intersection on the GPU, one method per program (METHOD_* define):
//  METHOD_CONE   cone stepping over a conservative cone map (see src/terrain/cone_map.h;
//                Policarpo & Oliveira, GPU Gems 3 ch. 18; Bán et al., "Robust Cone Step
//                Mapping", EGSR 2024), with every surface-candidate cell solved exactly by
//                the patch quadratic of surface.glsl: no refinement error, no holes.
//  METHOD_POM    linear search with a step count adapted to the view angle and a secant
//                refinement (Tatarchuk, "Practical Parallax Occlusion Mapping", 2006).
//  METHOD_LINEAR fixed-step march with bisection refinement: the naive baseline.
// Every ray is clipped by the terrain's bounding box first; rays that miss it cost one
// slab test.

struct TerrainHit {
  bool hit;
  float t;      // metres along rd
  int steps;    // loop iterations spent
  ivec2 cell;
  vec2 uv;      // cell-local position of the hit
};

TerrainHit terrainMiss(int steps) {
  TerrainHit h;
  h.hit = false;
  h.t = kBig;
  h.steps = steps;
  h.cell = ivec2(0);
  h.uv = vec2(0.0);
  return h;
}

TerrainHit terrainHitAt(float t, vec3 ro, vec3 rd, int steps) {
  TerrainHit h;
  h.hit = true;
  h.t = t;
  h.steps = steps;
  vec2 xz = ro.xz + rd.xz * t;
  h.cell = cellAt(xz);
  h.uv = clamp((xz - terrainGrid.xy) / terrainGrid.zw - vec2(h.cell), 0.0, 1.0);
  return h;
}

#if defined(METHOD_CONE)
TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget) {
  vec2 invRd = safeInverse(rd.xz);
  ivec2 stepDir = ivec2(rd.x > 0.0 ? 1 : -1, rd.z > 0.0 ? 1 : -1);
  vec2 exitSide = vec2(rd.x > 0.0 ? 1.0 : 0.0, rd.z > 0.0 ? 1.0 : 0.0);
  vec2 duvds = rd.xz / terrainGrid.zw;
  float horiz = length(rd.xz);
  float t = tStart;
  ivec2 c = cellAt(ro.xz + rd.xz * t);
  for (int i = 0; i < budget; ++i) {
    vec2 cellMin = terrainGrid.xy + vec2(c) * terrainGrid.zw;
    vec2 tSide = (cellMin + exitSide * terrainGrid.zw - ro.xz) * invRd;
    float tCellExit = min(min(tSide.x, tSide.y), tEnd);
    vec3 p = ro + rd * t;

    // Cone step: above the apex, the cone bounds how far the ray may go. Taken only when
    // it leaves the cell, which guarantees progress; otherwise the cell is solved below.
    vec2 cone = texelFetch(uCones, c, 0).rg;
    float apexY = terrainMin.w + cone.y * terrainMax.w;
    if (p.y > apexY) {
      float ratio = min(cone.x * terrainCone.x, 1e20);
      float denom = horiz - ratio * rd.y;
      float s = denom > 0.0 ? 0.999 * ratio * (p.y - apexY) / denom : kBig;
      if (t + s >= tCellExit) {
        t += s;
        if (t >= tEnd) return terrainMiss(i + 1);
        c = cellAt(ro.xz + rd.xz * t);
        continue;
      }
    }

    vec4 h = cellCorners(c);
    float yExit = ro.y + rd.y * tCellExit;
    if (min(p.y, yExit) <= maxOf(h)) {
      vec2 uv0 = (p.xz - cellMin) / terrainGrid.zw;
      float s = patchFirstHit(h, uv0, duvds, p.y, rd.y, max(tCellExit - t, 0.0));
      if (s >= 0.0) {
        TerrainHit r;
        r.hit = true;
        r.t = t + s;
        r.steps = i + 1;
        r.cell = c;
        r.uv = clamp(uv0 + duvds * s, 0.0, 1.0);
        return r;
      }
    }
    if (tCellExit >= tEnd) return terrainMiss(i + 1);
    t = tCellExit;
    if (tSide.x <= tSide.y) c.x += stepDir.x;
    else c.y += stepDir.y;
    if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, terrainSize.zw))) return terrainMiss(i + 1);
  }
  return terrainMiss(budget);
}
#else
// Height of the ray above the surface at t (negative below).
float rayClearance(vec3 ro, vec3 rd, float t) {
  vec3 p = ro + rd * t;
  return p.y - terrainHeightAt(p.xz);
}

TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget) {
#if defined(METHOD_POM)
  // More samples at grazing angles, where the ray crosses more relief per unit height.
  int n = max(8, int(mix(float(budget), float(budget) * 0.125, abs(rd.y))));
#else
  int n = budget;
#endif
  float dt = (tEnd - tStart) / float(n);
  float tPrev = tStart;
  float fPrev = rayClearance(ro, rd, tStart);
  if (fPrev <= 0.0) return terrainHitAt(tStart, ro, rd, 1);
  for (int i = 1; i <= n; ++i) {
    float t = tStart + dt * float(i);
    float f = rayClearance(ro, rd, t);
    if (f <= 0.0) {
      float a = tPrev, b = t, fa = fPrev, fb = f;
#if defined(METHOD_POM)
      // Secant iterations on the bracketing pair.
      for (int k = 0; k < 4; ++k) {
        float m = a + (b - a) * fa / (fa - fb);
        float fm = rayClearance(ro, rd, m);
        if (fm > 0.0) { a = m; fa = fm; } else { b = m; fb = fm; }
      }
      return terrainHitAt(a + (b - a) * fa / (fa - fb), ro, rd, i + 4);
#else
      for (int k = 0; k < 12; ++k) {
        float m = 0.5 * (a + b);
        if (rayClearance(ro, rd, m) > 0.0) a = m; else b = m;
      }
      return terrainHitAt(0.5 * (a + b), ro, rd, i + 12);
#endif
    }
    tPrev = t;
    fPrev = f;
  }
  return terrainMiss(n);
}
#endif

// The first point at or below the surface with t in [0, tMax].
TerrainHit marchTerrain(vec3 ro, vec3 rd, float tMax, int budget) {
  vec2 tb = rayBox(ro, safeInverse(rd), terrainMin.xyz, terrainMax.xyz);
  float t0 = max(tb.x, 0.0);
  float t1 = min(tb.y, tMax);
  if (!(t0 <= t1)) return terrainMiss(0);
  return marchTerrainRange(ro, rd, t0, t1, budget);
}
