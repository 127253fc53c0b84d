// Ray-terrain intersection on the GPU, one method per program (METHOD_* define):
//  METHOD_CONE   cone stepping over a conservative cone map (see src/terrain/cone_map.h;
//                Policarpo & Oliveira, GPU Gems 3 ch. 18; Bán et al., "Robust Cone Step
//                Mapping", EGSR 2024), with every surface-candidate cell solved exactly by
//                the patch quadratic of surface.glsl: no refinement error, no holes. Each
//                step leaves the cell it is in, so a budget of the cells a ray can cross
//                finishes any ray; where the cones are flat (beside sheer walls) it can
//                crawl a cell a step, so a view ray still going after
//                kConeStepsBeforeHierarchy steps goes on by METHOD_MAXMIP's traversal.
//  METHOD_MAXMIP hierarchical traversal of the maximum mipmap (src/terrain/max_mip.h;
//                Tevs, Ihrke & Seidel, I3D 2008), leaf cells solved exactly as above; no
//                bake, and its steps grow with log N beside walls where cone's grow with N.
//  METHOD_RELAXED relaxed cone stepping (Policarpo & Oliveira, GPU Gems 3 ch. 18; the
//                relaxed cone after Dummer 2006; the bake in src/terrain/cone_map.h):
//                steps to the side of a cone that the surface may enter but that no ray
//                heading for its apex can enter twice, until a step ends below the
//                surface; the cells of that last step are then solved exactly. Not
//                exact: a step can pass through a feature that lies inside a cone.
//  METHOD_RELAXED_BINARY the same steps, the last one halved render.binary_steps times
//                (the literature's finish): its depth error halves with each.
//                Both solve a cell exactly where the ray is below its cone's apex.
//  METHOD_POM    linear search with a step count adapted to the view angle and a secant
//                refinement (Tatarchuk, "Practical Parallax Occlusion Mapping", 2006).
//  METHOD_LINEAR fixed-step march with bisection refinement: the naive baseline.
// Every ray is clipped by the terrain's bounding box first; rays that miss it cost one
// slab test.

struct TerrainHit {
  bool hit;
  bool exhausted;  // no hit because the budget ran out: the answer is unknown
  float t;         // metres along rd
  int steps;       // loop iterations spent
  ivec2 cell;
  vec2 uv;         // cell-local position of the hit
  int part;        // kTerrainSurface, kTerrainWall, kTerrainApron or kTerrainClamp
  vec3 faceNormal; // a wall's or the apron's normal (unset on the surface)
};

TerrainHit terrainMiss(int steps) {
  TerrainHit h;
  h.hit = false;
  h.exhausted = false;
  h.t = kBig;
  h.steps = steps;
  h.cell = ivec2(0);
  h.uv = vec2(0.0);
  h.part = kTerrainSurface;
  h.faceNormal = vec3(0.0, 1.0, 0.0);
  return h;
}

TerrainHit terrainOutOfSteps(int steps) {
  TerrainHit h = terrainMiss(steps);
  h.exhausted = true;
  return h;
}

TerrainHit terrainHitAt(float t, vec3 ro, vec3 rd, int steps) {
  TerrainHit h;
  h.hit = true;
  h.exhausted = false;
  h.t = t;
  h.steps = steps;
  vec2 xz = ro.xz + rd.xz * t;
  h.cell = cellAt(xz);
  h.uv = clamp((xz - terrainGrid.xy) / terrainGrid.zw - vec2(h.cell), 0.0, 1.0);
  h.part = kTerrainSurface;
  h.faceNormal = vec3(0.0, 1.0, 0.0);
  return h;
}

// What a ray that reached tEnd, the end of its span, without a hit found. throughFloor:
// the ray leaves the terrain's box through its floor at tEnd. The surface lies above the
// floor everywhere, so such a ray has crossed it by tEnd: its span ends below the
// surface, whatever the float evaluation of the last cell says. (Far from the camera,
// camera-relative heights carry an ulp of a millimetre or more, as much as the box's
// pad, and a flat map seen from 10 km lost hits to that rounding.)
TerrainHit terrainSpanEnd(bool throughFloor, float tEnd, vec3 ro, vec3 rd, int steps) {
  return throughFloor ? terrainHitAt(tEnd, ro, rd, steps) : terrainMiss(steps);
}

// Height of the ray above the surface at t (negative below).
float rayClearance(vec3 ro, vec3 rd, float t) {
  vec3 p = ro + rd * t;
  return p.y - terrainHeightAt(p.xz);
}

#if defined(METHOD_CONE) || defined(METHOD_MAXMIP) || defined(METHOD_RELAXED) || defined(METHOD_RELAXED_BINARY)
// Where the ray enters cell c (min corner cellMin) at t, in the cell's own coordinates:
// clamped to the cell, since rounding the camera-relative position can put it a
// fraction of a millimetre outside, and a patch extrapolated past its edge is not the
// surface (on a 600:1 slope, 0.1 mm out is 6 cm too high: a false hit beside a spike).
vec2 cellEntryUv(vec2 cellMin, vec3 ro, vec3 rd, float t) {
  return clamp((ro.xz + rd.xz * t - cellMin) / terrainGrid.zw, 0.0, 1.0);
}

// The ray from t, at most to tSegmentEnd, inside cell c: the first point on or below
// its bilinear patch, exactly, or patchMiss(). The segment also ends where the ray
// leaves the cell in the cell's own coordinates, so the patch is never evaluated past
// the cell's edges; what lies beyond is the next cell's to test.
// exitSide: the cell-local coordinates of the sides the ray leaves by (0 or 1 per axis);
// sPerUv: metres along the ray per unit of u and v, terrainGrid.zw * safeInverse(rd.xz).
float cellFirstHit(ivec2 c, vec2 cellMin, vec3 ro, vec3 rd, vec2 exitSide, vec2 sPerUv, float t,
                   float tSegmentEnd) {
  vec2 uv0 = cellEntryUv(cellMin, ro, rd, t);
  vec2 duvds = rd.xz / terrainGrid.zw;
  vec2 sSide = (exitSide - uv0) * sPerUv;
  float sLen = clamp(min(sSide.x, sSide.y), 0.0, max(tSegmentEnd - t, 0.0));
  return patchFirstHit(cellCorners(c), uv0, duvds, ro.y + rd.y * t, rd.y, sLen);
}

TerrainHit cellHit(ivec2 c, vec2 cellMin, vec3 ro, vec3 rd, float t, float s, int steps) {
  TerrainHit r = terrainHitAt(t + s, ro, rd, steps);
  r.cell = c;
  r.uv = clamp(cellEntryUv(cellMin, ro, rd, t) + rd.xz / terrainGrid.zw * s, 0.0, 1.0);
  return r;
}
#endif

// How a walk of the cells ended, for the one place after its loop that builds the
// result: llvmpipe runs a loop's body until none of its SIMD lanes is left in it, with
// the code under a condition on which the lanes disagree run for all of them, masked;
// a result built at each return inside the loop cost every step.
const int kWalkOutOfSteps = 0;
const int kWalkCellHit = 1;     // in cell c, s metres past t
const int kWalkSpanEnd = 2;     // reached tEnd
const int kWalkTerrainHit = 3;  // at t, found by the binary finish

#if defined(METHOD_CONE) || defined(METHOD_MAXMIP) || defined(METHOD_RELAXED) || defined(METHOD_RELAXED_BINARY)
// The result of a walk that ended so (kWalk*), in cell c at t, s metres further on,
// after steps steps.
TerrainHit walkResult(int outcome, ivec2 c, vec3 ro, vec3 rd, float t, float s, int steps, float tEnd,
                      bool throughFloor) {
  if (outcome == kWalkCellHit)
    return cellHit(c, terrainGrid.xy + vec2(c) * terrainGrid.zw, ro, rd, t, s, steps);
  if (outcome == kWalkTerrainHit) return terrainHitAt(t, ro, rd, steps);
  if (outcome == kWalkSpanEnd) return terrainSpanEnd(throughFloor, tEnd, ro, rd, steps);
  return terrainOutOfSteps(steps);
}
#endif

#if defined(METHOD_MAXMIP) || defined(METHOD_CONE)
// Max-mip traversal of [tStart, tEnd] in at most budget steps. A node is skipped when
// the ray passes above its highest point over the node's whole xz square (the ray is
// straight, so its lowest point there is at one end); otherwise the ray descends into
// the child it is in, down to a leaf cell, which is solved exactly. After each step across a node's border the ray climbs as far as that
// border is also its ancestors' (Tevs et al. 2008) and the ray is above the ancestor.
// Node indices are integers, stepped across the exit side, so rounding never puts the
// ray back in the node it left.
TerrainHit maxMipRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor) {
  vec2 invRd = safeInverse(rd.xz);
  ivec2 stepDir = ivec2(rd.x > 0.0 ? 1 : -1, rd.z > 0.0 ? 1 : -1);
  vec2 exitSide = vec2(rd.x > 0.0 ? 1.0 : 0.0, rd.z > 0.0 ? 1.0 : 0.0);
  int top = terrainLevels.x;
  int level = top;
  float t = tStart;
  ivec2 node = cellAt(ro.xz + rd.xz * t) >> level;
  int outcome = kWalkOutOfSteps, steps = budget;
  float sHit = 0.0;
  for (int i = 0; i < budget; ++i) {
    vec2 nodeSize = terrainGrid.zw * float(1 << level);
    vec2 nodeMin = terrainGrid.xy + vec2(node) * nodeSize;
    vec2 tSide = (nodeMin + exitSide * nodeSize - ro.xz) * invRd;
    float tNodeExit = min(min(tSide.x, tSide.y), tEnd);
    float yLow = min(ro.y + rd.y * t, ro.y + rd.y * tNodeExit);
    float hMax = texelFetch(uMaxMip, node, level).r * terrainMax.w + terrainMin.w;
    if (yLow <= hMax) {
      if (level > 0) {
        --level;
        node = clamp(cellAt(ro.xz + rd.xz * t) >> level, node * 2, node * 2 + 1);
        continue;
      }
      float s = cellFirstHit(node, nodeMin, ro, rd, exitSide, terrainGrid.zw * invRd, t, tNodeExit);
      if (s >= 0.0) {
        sHit = s;
        outcome = kWalkCellHit;
        steps = i + 1;
        break;
      }
    }
    ivec2 next = node + (tSide.x <= tSide.y ? ivec2(stepDir.x, 0) : ivec2(0, stepDir.y));
    if (tNodeExit >= tEnd || any(lessThan(next, ivec2(0))) ||
        any(greaterThanEqual(next << level, terrainSize.zw))) {
      outcome = kWalkSpanEnd;
      steps = i + 1;
      break;
    }
    t = tNodeExit;
    // Climb only into a parent whose top the ray is above where it enters: below it, the
    // parent could not be skipped, and climbing would cost a step to come down again
    // (white noise under its own maxima thrashed so). Staying low is never wrong.
    float y = ro.y + rd.y * t;
    while (level < top && (next >> 1) != (node >> 1) &&
           y > texelFetch(uMaxMip, next >> 1, level + 1).r * terrainMax.w + terrainMin.w) {
      node >>= 1;
      next >>= 1;
      ++level;
    }
    node = next;
  }
  // A hit is in a leaf: node is its cell.
  return walkResult(outcome, node, ro, rd, t, sHit, steps, tEnd, throughFloor);
}
#endif

#if defined(METHOD_CONE) || defined(METHOD_RELAXED) || defined(METHOD_RELAXED_BINARY)
// Cone stepping, conservative or relaxed: one walk of the cells, which differ only in
// what a cone step may have crossed.
#if defined(METHOD_RELAXED) || defined(METHOD_RELAXED_BINARY)
const bool kRelaxedCones = true;
#else
const bool kRelaxedCones = false;
#endif
#if defined(METHOD_RELAXED_BINARY)
const bool kBinaryFinish = true;
#else
const bool kBinaryFinish = false;
#endif
// tResume: where a ray whose budget ran out stopped; [tStart, tResume) holds no hit.
TerrainHit coneStepRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor,
                         out float tResume) {
  vec2 invRd = safeInverse(rd.xz);
  ivec2 stepDir = ivec2(rd.x > 0.0 ? 1 : -1, rd.z > 0.0 ? 1 : -1);
  vec2 exitSide = vec2(rd.x > 0.0 ? 1.0 : 0.0, rd.z > 0.0 ? 1.0 : 0.0);
  float horiz = length(rd.xz);
  float t = tStart;
  ivec2 c = cellAt(ro.xz + rd.xz * t);
  // Relaxed: >= 0 while the cells up to tBelow, where the last relaxed step ended below
  // the surface, are being solved one by one for the crossing.
  float tBelow = -1.0;
  int outcome = kWalkOutOfSteps, steps = budget;
  float sHit = 0.0;
  for (int i = 0; i < budget; ++i) {
    vec2 cellMin = terrainGrid.xy + vec2(c) * terrainGrid.zw;
    vec2 tSide = (cellMin + exitSide * terrainGrid.zw - ro.xz) * invRd;
    float tCellExit = min(min(tSide.x, tSide.y), tEnd);
    vec3 p = ro + rd * t;

    // Cone step: above the apex, the cone bounds how far the ray may go. Taken only when
    // it leaves the cell, which guarantees progress; otherwise the cell is solved below.
    vec2 cone = texelFetch(uCones, c, 0).rg;
    float apexY = terrainMin.w + cone.y * terrainMax.w;
    if (tBelow < 0.0 && p.y > apexY) {
      float ratio = min(cone.x * terrainCone.x, 1e20);
      float denom = horiz - ratio * rd.y;
      // A conservative step stops a hair short of its cone; a relaxed one need not.
      float s = denom > 0.0 ? (kRelaxedCones ? 1.0 : 0.999) * ratio * (p.y - apexY) / denom : kBig;
      if (t + s >= tCellExit) {
        float tNext = t + s;
        // A conservative cone holds no surface; after a relaxed step, a ray still above
        // the surface has crossed nothing, by the cone's relaxed property.
        if (!kRelaxedCones || rayClearance(ro, rd, min(tNext, tEnd)) > 0.0) {
          if (tNext >= tEnd) {
            outcome = kWalkSpanEnd;
            steps = i + 1;
            break;
          }
          t = tNext;
          c = cellAt(ro.xz + rd.xz * t);
          continue;
        }
        tNext = min(tNext, tEnd);
        if (kBinaryFinish) {
          float a = t, b = tNext;
          int halvings = int(terrainCone.z);
          for (int k = 0; k < halvings; ++k) {
            float m = 0.5 * (a + b);
            if (rayClearance(ro, rd, m) > 0.0) a = m;
            else b = m;
          }
          t = 0.5 * (a + b);
          outcome = kWalkTerrainHit;
          steps = i + 1 + halvings;
          break;
        }
        tBelow = tNext;
      }
    }

    float yExit = ro.y + rd.y * tCellExit;
    if (min(p.y, yExit) <= maxOf(cellCorners(c))) {
      float s = cellFirstHit(c, cellMin, ro, rd, exitSide, terrainGrid.zw * invRd, t, tCellExit);
      if (s >= 0.0) {
        sHit = s;
        outcome = kWalkCellHit;
        steps = i + 1;
        break;
      }
    }
    // The cells of the last relaxed step held no crossing after all (its end was below
    // the surface by less than float can tell): cone steps again.
    if (tCellExit >= tBelow) tBelow = -1.0;
    ivec2 next = c + (tSide.x <= tSide.y ? ivec2(stepDir.x, 0) : ivec2(0, stepDir.y));
    if (tCellExit >= tEnd || any(lessThan(next, ivec2(0))) || any(greaterThanEqual(next, terrainSize.zw))) {
      outcome = kWalkSpanEnd;
      steps = i + 1;
      break;
    }
    t = tCellExit;
    c = next;
  }
  // Only cone hands an unfinished ray on: a relaxed walk's t need not be clear of the
  // surface behind it.
  tResume = outcome == kWalkOutOfSteps ? t : tStart;
  return walkResult(outcome, c, ro, rd, t, sHit, steps, tEnd, throughFloor);
}
#endif

#if defined(METHOD_MAXMIP)
TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor,
                             bool handOff) {
  return maxMipRange(ro, rd, tStart, tEnd, budget, throughFloor);
}
#elif defined(METHOD_CONE)
// Cone steps first, which finish most rays in a few steps. With handOff, a ray still
// going after kConeStepsBeforeHierarchy of them (one crawling beside a sheer wall, where
// the cones are flat and a step crosses one cell) goes on through the max-mip hierarchy
// from where it stopped, whose steps grow with log N there instead of N. Shadow rays
// do not hand off: it bought them nothing and cost the default frame 4% (their budget
// finishes them all the same; docs/benchmarks.md).
TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor,
                             bool handOff) {
  float tResume;
  int coneBudget = handOff ? min(budget, kConeStepsBeforeHierarchy) : budget;
  TerrainHit h = coneStepRange(ro, rd, tStart, tEnd, coneBudget, throughFloor, tResume);
  if (!h.exhausted || budget <= coneBudget) return h;
  TerrainHit rest = maxMipRange(ro, rd, tResume, tEnd, budget - coneBudget, throughFloor);
  rest.steps += coneBudget;
  return rest;
}
#elif defined(METHOD_RELAXED) || defined(METHOD_RELAXED_BINARY)
TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor,
                             bool handOff) {
  float tResume;
  return coneStepRange(ro, rd, tStart, tEnd, budget, throughFloor, tResume);
}
#else
TerrainHit marchTerrainRange(vec3 ro, vec3 rd, float tStart, float tEnd, int budget, bool throughFloor,
                             bool handOff) {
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
  // The fixed steps sampled the whole span: a miss, not a budget that ran out.
  return terrainSpanEnd(throughFloor, tEnd, ro, rd, n);
}
#endif

#if defined(HAS_SKIRT)
// The skirt's apron (terrain.edge), y = the box's floor outside the map, for a ray that
// missed the map (src/terrain/reference.cpp intersectApron: inside the map the surface
// lies above the plane, so a ray crossing it there met the map first).
TerrainHit apronHit(vec3 ro, vec3 rd, float tMax, int steps) {
  float floorY = terrainMin.y;
  bool outside = any(lessThan(ro.xz, terrainMin.xz)) || any(greaterThan(ro.xz, terrainMax.xz));
  float t = -1.0;
  if (ro.y <= floorY)
    t = outside ? 0.0 : -1.0;  // starts in the ground beyond the map
  else if (rd.y < 0.0)
    t = (floorY - ro.y) / rd.y;
  if (!(t >= 0.0 && t <= tMax)) return terrainMiss(steps);
  TerrainHit h = terrainHitAt(t, ro, rd, steps);
  h.part = kTerrainApron;
  return h;
}
#endif

#if defined(HAS_CLAMP_EDGE)
// terrain.edge = clamp: beyond the map each border sample's height continues outwards,
// and the corner's beyond a corner (src/terrain/reference.cpp intersectClamp, the same
// walk in double). The ray's stretch outside the map is cut where it crosses the lines
// through the map's sides: in a corner quadrant the ground is flat; in a strip beside a
// side it is the border's profile, linear across each border cell, where the ray's
// height above it is linear too and crosses zero at most once. Finite: a strip's walk
// ends within the border's cells.
float borderHeight(ivec2 texel) {
  return texelFetch(uHeights, texel, 0).r * terrainMax.w + terrainMin.w;
}

const float kNoRoot = 3e38;  // beyond any tMax, kBig included

TerrainHit clampHit(vec3 ro, vec3 rd, float tMax, int steps) {
  vec2 lo = terrainGrid.xy, hi = terrainGrid.xy + terrainGrid.zw * vec2(terrainSize.zw);
  // Where the ray crosses the four lines through the sides (kNoRoot where it does not
  // ahead), sorted by a comparator network: no dynamically indexed arrays, which
  // llvmpipe miscompiled here.
  vec4 c4 = vec4(kNoRoot);
  if (rd.x != 0.0) c4.xy = (vec2(lo.x, hi.x) - ro.x) / rd.x;
  if (rd.z != 0.0) c4.zw = (vec2(lo.y, hi.y) - ro.z) / rd.z;
  c4 = mix(c4, vec4(kNoRoot), lessThanEqual(c4, vec4(0.0)));
  c4 = vec4(min(c4.x, c4.y), max(c4.x, c4.y), min(c4.z, c4.w), max(c4.z, c4.w));
  c4 = vec4(min(c4.x, c4.z), min(c4.y, c4.w), max(c4.x, c4.z), max(c4.y, c4.w));
  c4 = vec4(c4.x, min(c4.y, c4.z), max(c4.y, c4.z), c4.w);
  c4 = min(c4, vec4(tMax));
  for (int k = 0; k < 5; ++k) {
    float t0 = k == 0 ? 0.0 : (k == 1 ? c4.x : (k == 2 ? c4.y : (k == 3 ? c4.z : c4.w)));
    float t1 = k == 0 ? c4.x : (k == 1 ? c4.y : (k == 2 ? c4.z : (k == 3 ? c4.w : tMax)));
    if (t1 < t0 || (t1 == t0 && k > 0)) continue;
    vec2 mid = ro.xz + rd.xz * (0.5 * t0 + 0.5 * t1);
    // Nothing beyond the map is higher than the map's top: the stretch above it is
    // skipped (a rising ray's whole stretch, once it is above).
    if (rd.y < 0.0) t0 = max(t0, (terrainMax.y - ro.y) / rd.y);
    else if (ro.y + rd.y * t0 > terrainMax.y) continue;
    if (t0 > t1) continue;
    bool outX = mid.x < lo.x || mid.x > hi.x, outZ = mid.y < lo.y || mid.y > hi.y;
    if (!outX && !outZ) continue;  // over the map: the march's
    if (outX && outZ) {
      ivec2 corner = ivec2(mid.x < lo.x ? 0 : terrainSize.z, mid.y < lo.y ? 0 : terrainSize.w);
      float fa = ro.y + rd.y * t0 - borderHeight(corner);
      float t = fa <= 0.0 ? t0 : (rd.y < 0.0 ? t0 + fa / -rd.y : kNoRoot);
      if (t <= t1) {
        TerrainHit h = terrainHitAt(t, ro, rd, steps + 1);
        h.part = kTerrainClamp;
        h.faceNormal = vec3(0.0, 1.0, 0.0);
        return h;
      }
      continue;
    }
    // A strip: the profile runs along z beside the x sides, along x beside the z sides.
    int cells = outX ? terrainSize.w : terrainSize.z;
    int fixedIndex = outX ? (mid.x < lo.x ? 0 : terrainSize.z) : (mid.y < lo.y ? 0 : terrainSize.w);
    float cell = outX ? terrainGrid.w : terrainGrid.z;
    float ua = ((outX ? ro.z : ro.x) - (outX ? lo.y : lo.x)) / cell, du = (outX ? rd.z : rd.x) / cell;
    float ta = t0;
    int c = clamp(int(floor(ua + du * t0)), 0, cells - 1);
    if (du < 0.0 && ua + du * t0 == float(c) && c > 0) --c;
    for (int i = 0; i <= cells; ++i) {
      ++steps;
      float u = clamp(ua + du * ta, float(c), float(c + 1));
      float h0 = borderHeight(outX ? ivec2(fixedIndex, c) : ivec2(c, fixedIndex));
      float h1 = borderHeight(outX ? ivec2(fixedIndex, c + 1) : ivec2(c + 1, fixedIndex));
      float fa = ro.y + rd.y * ta - mix(h0, h1, u - float(c));
      float tNext = du > 0.0 ? (float(c + 1) - ua) / du : (du < 0.0 ? (float(c) - ua) / du : kBig);
      float tb = min(tNext, t1);
      float slope = rd.y - (h1 - h0) * du;  // d(height above the ground)/dt in the cell
      float t = fa <= 0.0 ? ta : (slope < 0.0 ? ta + fa / -slope : kNoRoot);
      if (t <= tb) {
        TerrainHit h = terrainHitAt(t, ro, rd, steps);
        h.part = kTerrainClamp;
        h.faceNormal = normalize(outX ? vec3(0.0, 1.0, -(h1 - h0) / cell) : vec3(-(h1 - h0) / cell, 1.0, 0.0));
        return h;
      }
      if (tb >= t1) break;
      ta = tb;
      c += du > 0.0 ? 1 : -1;
      if (c < 0 || c >= cells) break;
    }
  }
  return terrainMiss(steps);
}
#endif

// The first point at or below the surface with t in [0, tMax]. handOff: a view ray,
// which cone may hand to the hierarchy (marchTerrainRange); false for shadow rays.
TerrainHit marchTerrain(vec3 ro, vec3 rd, float tMax, int budget, bool handOff) {
  vec3 invRd = safeInverse(rd);
  vec3 tNear = min((terrainMin.xyz - ro) * invRd, (terrainMax.xyz - ro) * invRd);
  vec2 tb = rayBox(ro, invRd, terrainMin.xyz, terrainMax.xyz);
  float t0 = max(tb.x, 0.0);
  float t1 = min(tb.y, tMax);
  TerrainHit h = terrainMiss(0);
  if (t0 <= t1) {
    // The floor's slab is the nearest exit, and the ray gets there.
    bool throughFloor = rd.y < 0.0 && tb.y <= tMax && (terrainMin.y - ro.y) * invRd.y <= tb.y;
    h = marchTerrainRange(ro, rd, t0, t1, budget, throughFloor, handOff);
    // A ray that enters through a side below the border is stopped where it enters: a
    // wall, facing the way the ray came.
    if (h.hit && tb.x > 0.0 && h.t <= tb.x && tNear.y < tb.x) {
      h.part = kTerrainWall;
      h.faceNormal = tNear.x >= tNear.z ? vec3(-sign(rd.x), 0.0, 0.0) : vec3(0.0, 0.0, -sign(rd.z));
    }
  }
#if defined(HAS_SKIRT)
  if (ON_SKIRT && !h.hit && !h.exhausted) h = apronHit(ro, rd, tMax, h.steps);
#endif
#if defined(HAS_CLAMP_EDGE)
  // Up to the map's own hit: a ray that enters a side below the border meets the clamped
  // ground first.
  if (ON_CLAMP_EDGE && !h.exhausted) {
    TerrainHit beyond = clampHit(ro, rd, h.hit ? h.t : tMax, h.steps);
    if (beyond.hit) h = beyond;
    else h.steps = beyond.steps;
  }
#endif
  return h;
}
