// The scene's SDF objects: uniform block, distance, sphere tracing, normals and soft
// shadows. Objects combine in groups: a union object opens one, and each following
// object acts on it by its operator (subtraction, intersection, smooth variants). The
// distance functions are those of sdf/primitives.glsl, shared with the CPU reference
// (src/sdf/sdf_scene.cpp).
#define real float
#include "sdf/primitives.glsl"
#undef real

#include "common/ids.glsl"

// render.object_bounds = false compiles every bounding acceleration of the objects out
// (NO_OBJECT_BOUNDS), as a check that none of them changes the image.
#if defined(NO_OBJECT_BOUNDS)
const bool kObjectBounds = false;
#else
const bool kObjectBounds = true;
#endif
// Some object is repeated (objects[].repeat; src/render/features.h kFeatureRepetition).
#if defined(HAS_REPETITION)
const bool kRepetition = true;
#else
const bool kRepetition = false;
#endif

// Fields documented in structs SdfObjectUniform and ObjectUniforms
// (src/render/frame_uniforms.h).
struct SdfObject {
  vec4 positionScale;
  vec4 rot0, rot1, rot2;  // localFromWorld[0..2]
  vec4 shape;
  vec4 halfSize;
  ivec4 ids;
  vec4 blendBound;
  vec4 repeatSpacing;
  vec4 repeatCount;
  vec4 localBound;
  vec4 copyExtent;
};

layout(std140, binding = kBindingObjects) uniform Objects {
  ivec4 objectCount;
  vec4 sceneBoxMin, sceneBoxMax;
  vec4 groupBoxMin[kMaxSdfObjects];
  vec4 groupBoxMax[kMaxSdfObjects];
  ivec4 groupRange[kMaxSdfObjects];
  SdfObject objects[kMaxSdfObjects];
  vec4 materialAlbedo[kMaxSdfMaterials];
  vec4 materialEmission[kMaxSdfMaterials];
  ivec4 materialIds[kMaxSdfMaterials];
  vec4 materialTexture[kMaxSdfMaterials];
};

// One copy of object o at offset d from its position. Where the distance to a local box
// holding the copy is at least limit, that cheap lower bound is returned instead: the
// callers need the exact distance only below limit.
float copyDistance(SdfObject o, vec3 d, float limit) {
  vec3 q = vec3(dot(o.rot0.xyz, d), dot(o.rot1.xyz, d), dot(o.rot2.xyz, d)) / o.positionScale.w;
  float boxBound = sdBox(q, o.localBound.xyz) * o.positionScale.w;
  int type = o.ids.x;
  if (kObjectBounds && boxBound >= limit) return boxBound;
  float a = o.shape.x, b = o.shape.y, c = o.shape.z;
  int iterations = int(o.shape.w);
  // Only the shapes the scene uses are compiled in (HAS_SDF_*, src/render/features.h):
  // on llvmpipe every shape compiled in here costs, whatever the type (docs/benchmarks.md).
  float r = 0.0;
#if defined(HAS_SDF_SPHERE)
  if (type == kSdfSphere) r = sdSphere(q, a);
#endif
#if defined(HAS_SDF_BOX)
  if (type == kSdfBox) r = sdBox(q, o.halfSize.xyz);
#endif
#if defined(HAS_SDF_ROUND_BOX)
  if (type == kSdfRoundBox) r = sdRoundBox(q, o.halfSize.xyz, a);
#endif
#if defined(HAS_SDF_TORUS)
  if (type == kSdfTorus) r = sdTorus(q, vec2(a, b));
#endif
#if defined(HAS_SDF_CAPSULE)
  if (type == kSdfCapsule) r = sdCapsule(q, 0.5 * b, a);
#endif
#if defined(HAS_SDF_CYLINDER)
  if (type == kSdfCylinder) r = sdCylinder(q, 0.5 * b, a);
#endif
#if defined(HAS_SDF_CONE)
  if (type == kSdfCone) r = sdCappedCone(q, 0.5 * b, a, c);
#endif
#if defined(HAS_SDF_HEX_PRISM)
  if (type == kSdfHexPrism) r = sdHexPrism(q, vec2(a, 0.5 * b));
#endif
#if defined(HAS_SDF_MENGER)
  if (type == kSdfMenger) r = sdMenger(q, iterations);
#endif
#if defined(HAS_SDF_MANDELBULB)
  if (type == kSdfMandelbulb) r = sdMandelbulb(q, iterations);
#endif
#if defined(HAS_SDF_MANDELBOX)
  if (type == kSdfMandelbox) r = sdMandelbox(q, iterations);
#endif
  // Both are lower bounds of the distance, and the box's the tighter one outside the
  // box for the fractals' estimates (which AO and the penumbra read as clearance).
  return max(r * o.positionScale.w, boxBound);
}

// Object i, all its copies: the nearest cell's and, along each repeated axis, the
// neighbour on p's side (as objectDistance in src/sdf/sdf_scene.cpp). One call site of
// copyDistance, so that the shader inlines each distance function once.
float objectDistance(int i, vec3 p, float limit) {
  SdfObject o = objects[i];
  vec3 rel = p - o.positionScale.xyz;
  bool repeated = kRepetition && o.repeatCount.w > 0.5;
  vec3 id = vec3(0.0), nb = vec3(0.0);
  float d = kBig;
  if (repeated) {
    id = repeatCell(rel, o.repeatSpacing.xyz, o.repeatCount.xyz);
    nb = repeatNeighbour(rel, o.repeatSpacing.xyz, o.repeatCount.xyz);
    d = repeatFarBound(rel, o.repeatSpacing.xyz, o.repeatCount.xyz, id, nb, o.copyExtent.xyz);
  }
  for (int corner = 0; corner < (repeated ? 8 : 1); ++corner) {
    vec3 cell = mix(id, nb, bvec3((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0));
    if (corner != 0 && cell == id) continue;
    d = min(d, copyDistance(o, rel - o.repeatSpacing.xyz * cell, limit));
  }
  return d;
}

// Group g: its first object, acted on by each of the others' operators in turn.
// x = distance, y = material. Exact below limit (to within a smooth union's blend), a
// lower bound above it: every operator is monotone in its first operand, and so are
// union and intersection in the second, which may therefore be bounded too; a
// subtrahend must be exact.
vec2 groupSdf(int g, vec3 p, float limit) {
  ivec2 range = groupRange[g].xy;
  vec2 acc = vec2(kBig, 0.0);
  for (int i = range.x; i < range.y; ++i) {
    int op = i == range.x ? kOpUnion : objects[i].ids.y;
    // A plain subtraction changes nothing where the distance so far is above minus the
    // distance to the member's bounding sphere (a lower bound of its own distance).
    float bound = length(p - objects[i].positionScale.xyz) - objects[i].blendBound.y;
    if (kObjectBounds && op == kOpSubtract && acc.x >= -bound) continue;
    float k = objects[i].blendBound.x;
    float d = objectDistance(i, p, op == kOpSubtract || op == kOpSmoothSubtract ? kBig : limit + k);
    float mat = float(objects[i].ids.z);
    if (op == kOpUnion) acc = vec2(d, mat);
    else if (op == kOpSubtract) acc.x = opSubtract(acc.x, d);
    else if (op == kOpIntersect) acc.x = opIntersect(acc.x, d);
    else if (op == kOpSmoothUnion) acc = vec2(opSmoothUnion(acc.x, d, k), d < acc.x ? mat : acc.y);
    else if (op == kOpSmoothSubtract) acc.x = opSmoothSubtract(acc.x, d, k);
    else acc.x = opSmoothIntersect(acc.x, d, k);
  }
  return acc;
}

// The groups a shadow ray or an AO sample may meet, as a mask of candidates
// (kMaxSdfObjects <= 32), visited in order by nextGroup: each lane then loops over its
// own candidates only. A loop over all the groups that skipped the others still ran the
// march (or distance) of each once, masked, for lanes that all skipped it: llvmpipe
// runs a loop's body once before it finds no lane left in it. (The primary trace keeps
// its loop over every group: there, lanes agree on the groups, and indexing them per
// lane cost more than it saved: docs/benchmarks.md.) Removes and returns the lowest.
int nextGroup(inout uint candidates) {
  int g = findLSB(candidates);
  candidates &= candidates - 1u;
  return g;
}

// Distance from p to group g's box (0 inside): a lower bound of the group's distance.
float groupBoxDistance(int g, vec3 p) {
  vec3 outside = max(max(groupBoxMin[g].xyz - p, p - groupBoxMax[g].xyz), vec3(0.0));
  return length(outside);
}

// The union of the groups, exact below limit (and limit itself where nothing is
// nearer). A group is evaluated only where its box is nearer than the
// distance so far: elsewhere it cannot be the minimum, and its (possibly costly)
// distance is skipped.
float sceneSdf(vec3 p, float limit) {
  float best = limit;
  uint candidates = 0u;
  for (int g = 0; g < objectCount.y; ++g)
    if (!kObjectBounds || groupBoxDistance(g, p) < best) candidates |= 1u << uint(g);
  while (candidates != 0u) {
    int g = nextGroup(candidates);
    if (kObjectBounds && groupBoxDistance(g, p) >= best) continue;
    best = min(best, groupSdf(g, p, best).x);
  }
  return best;
}

// A lower bound of the distance from p to every object: the nearest group box, or kBig
// when the box around them all is farther than reach.
float sdfBoundDistance(vec3 p, float reach) {
  vec3 outside = max(max(sceneBoxMin.xyz - p, p - sceneBoxMax.xyz), vec3(0.0));
  if (!kObjectBounds) return 0.0;
  if (length(outside) > reach) return kBig;
  float d = kBig;
  for (int g = 0; g < objectCount.y; ++g) d = min(d, groupBoxDistance(g, p));
  return d;
}

// The hit tolerance at distance t along a primary ray, metres: a fifth of the pixel's
// footprint (2 t tan(fovY/2) / height), and 0.1 mm near the eye. A tighter one buys
// only steps, at silhouettes and in fractal detail, that the pixel cannot show.
float sdfHitTolerance(float t) { return 1e-4 + 0.4 * t * camUp.w / viewport.y; }

// The span of a ray inside group g's box grown by margin metres; empty (x > y) if it
// misses. invRd = safeInverse(rd).
vec2 groupSpan(int g, vec3 ro, vec3 invRd, float margin) {
  if (!kObjectBounds) return vec2(-kBig, kBig);
  return rayBox(ro, invRd, groupBoxMin[g].xyz - margin, groupBoxMax[g].xyz + margin);
}

#include "sdf/hit.glsl"

// The scene is the union of its groups, so a ray's first hit is the nearest of each
// group's first hit: each group is traced alone, against its own distance only, and
// only inside its box and before the nearest hit so far.
//
// Sphere tracing (Hart 1996) with over-relaxation (Keinert et al. 2014, "Enhanced
// sphere tracing"): steps of omega * d while successive unbounding spheres overlap, and
// a plain step back from the last point where they do not, so no surface is skipped.
// The hit tolerance grows with distance, about a fifth of a pixel, so far objects cost
// no more steps than the pixel footprint warrants. budget bounds the steps of all
// groups together.
//
// With insideGroup >= 0 the ray starts inside that group (glass) and is traced, in plain
// steps of the negated distance, to where it leaves; t is then the exit, hit or not.
// One function for both, so that the shader inlines the scene's distance once for them.
SdfHit traceObjects(vec3 ro, vec3 rd, float tMax, int budget, int insideGroup) {
  SdfHit h;
  h.hit = false;
  h.t = kBig;
  h.material = 0;
  h.group = 0;
  h.steps = 0;
  if (!ON_SDF) return h;
  bool inside = insideGroup >= 0;
  float tBest = tMax, tLast = 0.0;
  vec3 invRd = safeInverse(rd);
  // One test for the whole scene first: most rays pass every object by.
  vec2 sceneSpan = rayBox(ro, invRd, sceneBoxMin.xyz, sceneBoxMax.xyz);
  bool near = !kObjectBounds || (sceneSpan.x <= sceneSpan.y && sceneSpan.y >= 0.0 && sceneSpan.x <= tMax);
  int first = inside ? insideGroup : 0;
  int end = inside ? insideGroup + 1 : (near ? objectCount.y : 0);
  for (int g = first; g < end; ++g) {
    vec2 span = inside ? vec2(0.0, kBig) : groupSpan(g, ro, invRd, 0.0);
    float t = max(span.x, 0.0), tEnd = min(span.y, tBest);
    float omega = inside ? 1.0 : 1.6, prevRadius = 0.0, stepLength = 0.0;
    // Unbounded (a check), each group has the whole budget: see sdfSoftShadow.
    int stepsBefore = kObjectBounds ? 0 : h.steps;
    while (t < tEnd && h.steps - stepsBefore < budget) {
      vec2 d = groupSdf(g, ro + rd * t, kBig);
      if (inside) d.x = -d.x;
      float radius = abs(d.x);
      ++h.steps;
      // The relaxed step overshot: this sphere and the last do not overlap. Go back to
      // the last point's safe step and relax no more.
      if (omega > 1.0 && radius + prevRadius < stepLength) {
        t -= stepLength - prevRadius;
        stepLength = prevRadius;
        omega = 1.0;
        continue;
      }
      float eps = inside ? 1e-4 + 1e-5 * t : sdfHitTolerance(t);
      if (d.x < eps) {
        h.hit = true;
        h.t = tBest = t;
        h.material = int(d.y);
        h.group = g;
        break;
      }
      prevRadius = radius;
      // A relaxed step past the span's end could not be checked by the next one: the
      // last step before it is a plain one.
      stepLength = t + d.x * omega < tEnd ? d.x * omega : d.x;
      t += stepLength;
    }
    tLast = t;
  }
  if (inside && !h.hit) h.t = tLast;
  return h;
}

// The surface normal of group g at p, by tetrahedral central differences (four
// evaluations of that group alone, in a loop so that it is inlined once).
vec3 sdfNormal(vec3 p, float t, int g) {
  float e = 2e-4 + 0.1 * t * camUp.w / viewport.y;  // a twentieth of a pixel
  vec3 n = vec3(0.0);
  for (int i = 0; i < 4; ++i) {
    vec3 k = vec3(((i + 3) >> 1) & 1, (i >> 1) & 1, i & 1) * 2.0 - 1.0;
    n += k * groupSdf(g, p + k * e, kBig).x;
  }
  // Where the differences vanish in float (at the centre of a sphere 1e4 m wide the
  // distance's ulp outgrows e), any unit vector is as good as another, and NaN is not.
  float len = length(n);
  return len > 1e-30 ? n / len : vec3(0.0, 1.0, 0.0);
}

// The farthest t at which a ray from ro can meet group g's box: the distance to its
// centre plus its half diagonal.
float groupReach(int g, vec3 ro) {
  return length(0.5 * (groupBoxMin[g].xyz + groupBoxMax[g].xyz) - ro) +
         0.5 * length(groupBoxMax[g].xyz - groupBoxMin[g].xyz);
}

// Soft shadow towards l from the objects (Quilez's improved penumbra estimate):
// 1 = lit, 0 = umbra (glass: its transmittance); k sets the penumbra's sharpness. The estimate is a minimum over
// the ray of the scene's clearance, and the scene's is the least of its groups', so
// each group is marched alone inside its box (grown by the penumbra's reach), up to tMax.
float sdfSoftShadow(vec3 ro, vec3 l, float k, float tMax) {
  if (!ON_SDF) return 1.0;
  const float tMin = 1e-3;
  float res = 1.0;
  vec3 invL = safeInverse(l);
  float sceneFar = length(0.5 * (sceneBoxMin.xyz + sceneBoxMax.xyz) - ro) + 0.5 * length(sceneBoxMax.xyz - sceneBoxMin.xyz);
  vec2 sceneSpan = rayBox(ro, invL, sceneBoxMin.xyz - sceneFar / k, sceneBoxMax.xyz + sceneFar / k);
  bool near = !kObjectBounds || (sceneSpan.x <= sceneSpan.y && sceneSpan.y >= 0.0 && sceneSpan.x <= tMax);
  uint candidates = 0u;
  for (int g = 0; near && g < objectCount.y; ++g) {
    vec2 span = groupSpan(g, ro, invL, groupReach(g, ro) / k);
    if (max(span.x, tMin) <= min(span.y, tMax)) candidates |= 1u << uint(g);
  }
  while (candidates != 0u && res > 1e-3) {
    int g = nextGroup(candidates);
    // Only clearances below t / k darken: a ray that keeps farther than that from the
    // group's box, up to the farthest t it could meet the box at, is not shadowed by it.
    vec2 span = groupSpan(g, ro, invL, groupReach(g, ro) / k);
    float t = max(span.x, tMin), tEnd = min(span.y, tMax);
    float prevH = -1.0, stepLength = 0.0;  // the last sample's distance (-1: none yet)
    float groupRes = 1.0;
    // Each group has its own budget: a shared one, spent by the groups before, starved
    // the rest and leaked light.
    for (int steps = 0; t <= tEnd && steps < 128; ++steps) {
      // The exact distance, not the cheap bound the tracer takes far from a copy: the
      // estimate below reads any shortfall as shadow. (A bound beside an exact radius
      // once cut a sphere's shadow into sharp fragments.) It costs nothing measurable
      // on the hero, classic and fractals showcases at 640x360.
      float h = groupSdf(g, ro + l * t, kBig).x;
      // Closest approach between this sphere and the last, stepLength behind: where
      // their boundaries meet, y behind t, the ray passes at about sqrt(h^2 - y^2). One
      // at or behind the ray's start is the surface the ray leaves, not an occluder.
      // Where the spheres do not meet ahead of the last one (an estimate that is not
      // 1-Lipschitz, as the fractals' and smooth blends'), the plain estimate.
      float y = prevH >= 0.0 ? (h * h - prevH * prevH + stepLength * stepLength) / (2.0 * stepLength) : 0.0;
      float tc = t - y;
      if (y > 0.0 && y < h && tc > tMin) groupRes = min(groupRes, k * sqrt(h * h - y * y) / tc);
      else groupRes = min(groupRes, k * h / t);
      if (h < 1e-4 || groupRes < 1e-3) {
        groupRes = 0.0;
        break;
      }
      if (t >= tEnd) break;
      // The span's end is sampled too: a penumbra that peaks between the last step and
      // the end (a lamp post's top, just short of its lamp) would otherwise depend on
      // where the steps happened to fall, and so on where the span began.
      stepLength = min(h, tEnd - t);
      prevH = h;
      t += stepLength;
    }
    // Glass lets light through: its shadow is lightened by what two interfaces at normal
    // incidence and its tint pass, (1 - F0)^2 * mean tint. (The light is not focused:
    // no caustics.)
    int material = objects[groupRange[g].x].ids.z;
    if (materialIds[material].x == kMaterialGlass) {
      float ior = materialAlbedo[material].w, f0 = (ior - 1.0) * (ior - 1.0) / ((ior + 1.0) * (ior + 1.0));
      float transmittance = (1.0 - f0) * (1.0 - f0) * dot(materialAlbedo[material].rgb, vec3(1.0 / 3.0));
      groupRes = mix(groupRes, 1.0, transmittance);
    }
    res = min(res, groupRes);
  }
  return clamp(res, 0.0, 1.0);
}
