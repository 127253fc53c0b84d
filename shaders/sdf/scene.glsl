// The scene's SDF objects: uniform block, distance, sphere tracing, normals and soft
// shadows. Objects combine left to right by each one's operator (union, subtraction,
// intersection, or their smooth variants); the distance functions are those of
// sdf/primitives.glsl, shared with the CPU reference (src/sdf/sdf_scene.cpp).
#define real float
#include "sdf/primitives.glsl"
#undef real

struct SdfObject {
  vec4 positionScale;  // camera-relative position; w = scale
  vec4 rot0, rot1, rot2;  // rows of localFromWorld
  vec4 params;         // a, b, c, fractal iterations
  vec4 halfSize;       // box half extents
  ivec4 info;          // type, op, material
  vec4 extra;          // blend radius, bounding radius
};

layout(std140, binding = 2) uniform Objects {
  ivec4 objectCount;
  SdfObject objects[32];
  vec4 materialAlbedo[16];    // rgb albedo / F0 / tint; w = roughness (metal) or index of refraction (glass)
  vec4 materialEmission[16];  // rgb, w = type: 0 diffuse, 1 metal, 2 emissive, 3 mirror, 4 glass
};

float objectDistance(int i, vec3 p) {
  SdfObject o = objects[i];
  vec3 d = p - o.positionScale.xyz;
  vec3 q = vec3(dot(o.rot0.xyz, d), dot(o.rot1.xyz, d), dot(o.rot2.xyz, d)) / o.positionScale.w;
  float a = o.params.x, b = o.params.y, c = o.params.z;
  float r;
  int type = o.info.x;
  if (type == 0) r = sdSphere(q, a);
  else if (type == 1) r = sdBox(q, o.halfSize.xyz);
  else if (type == 2) r = sdRoundBox(q, o.halfSize.xyz, a);
  else if (type == 3) r = sdTorus(q, vec2(a, b));
  else if (type == 4) r = sdCapsule(q, 0.5 * b, a);
  else if (type == 5) r = sdCylinder(q, 0.5 * b, a);
  else if (type == 6) r = sdCappedCone(q, 0.5 * b, a, c);
  else if (type == 7) r = sdHexPrism(q, vec2(a, 0.5 * b));
  else if (type == 8) r = sdMenger(q, int(o.params.w));
  else if (type == 9) r = sdMandelbulb(q, int(o.params.w));
  else r = sdMandelbox(q, int(o.params.w));
  return r * o.positionScale.w;
}

// x = distance, y = material of the surface nearest p.
vec2 sceneSdf(vec3 p) {
  vec2 acc = vec2(kBig, 0.0);
  for (int i = 0; i < objectCount.x; ++i) {
    int op = objects[i].info.y;
    // A union member can only lower the distance where its bounding sphere is nearer
    // than the distance so far: elsewhere its (possibly costly) evaluation is skipped.
    // The sphere's distance is itself a valid lower bound of the member's.
    if (i > 0 && op == 0) {
      float bound = length(p - objects[i].positionScale.xyz) - objects[i].extra.y;
      if (bound >= acc.x) continue;
    }
    float d = objectDistance(i, p);
    float mat = float(objects[i].info.z);
    float k = objects[i].extra.x;
    if (i == 0) { acc = vec2(d, mat); continue; }
    if (op == 0) acc = d < acc.x ? vec2(d, mat) : acc;
    else if (op == 1) acc.x = opSubtract(acc.x, d);
    else if (op == 2) acc.x = opIntersect(acc.x, d);
    else if (op == 3) acc = vec2(opSmoothUnion(acc.x, d, k), d < acc.x ? mat : acc.y);
    else if (op == 4) acc.x = opSmoothSubtract(acc.x, d, k);
    else acc.x = opSmoothIntersect(acc.x, d, k);
  }
  return acc;
}

// A lower bound of the distance from p to every object: the nearest bounding sphere.
float sdfBoundDistance(vec3 p) {
  float d = kBig;
  for (int i = 0; i < objectCount.x; ++i) d = min(d, length(p - objects[i].positionScale.xyz) - objects[i].extra.y);
  return d;
}

// The span of the ray inside the objects' bounding spheres: nothing is traced outside.
vec2 sdfBounds(vec3 ro, vec3 rd) {
  vec2 span = vec2(kBig, -kBig);
  for (int i = 0; i < objectCount.x; ++i) {
    vec3 oc = ro - objects[i].positionScale.xyz;
    float r = objects[i].extra.y;
    float b = dot(oc, rd), c = dot(oc, oc) - r * r, disc = b * b - c;
    if (disc < 0.0) continue;
    float s = sqrt(disc);
    span = vec2(min(span.x, -b - s), max(span.y, -b + s));
  }
  return vec2(max(span.x, 0.0), span.y);
}

struct SdfHit {
  bool hit;
  float t;
  int material;
  int steps;
};

// Sphere tracing (Hart 1996) with a hit tolerance that grows with distance, so that
// far objects cost no more steps than the pixel footprint warrants.
SdfHit traceSdf(vec3 ro, vec3 rd, float tMax, int budget) {
  SdfHit h;
  h.hit = false;
  h.t = kBig;
  h.material = 0;
  h.steps = 0;
  vec2 span = sdfBounds(ro, rd);
  float t = span.x, tEnd = min(span.y, tMax);
  for (int i = 0; i < budget && t < tEnd; ++i) {
    vec2 d = sceneSdf(ro + rd * t);
    float eps = 1e-4 + 2e-4 * t * camUp.w / viewport.y;  // about a fifth of a pixel
    h.steps = i + 1;
    if (d.x < eps) {
      h.hit = true;
      h.t = t;
      h.material = int(d.y);
      return h;
    }
    t += d.x;
  }
  return h;
}

// From inside an object to where the ray leaves it: tracing the negated distance.
SdfHit traceSdfInside(vec3 ro, vec3 rd, int budget) {
  SdfHit h;
  h.hit = false;
  h.t = 0.0;
  h.material = 0;
  h.steps = 0;
  float t = 0.0;
  for (int i = 0; i < budget; ++i) {
    float d = -sceneSdf(ro + rd * t).x;
    h.steps = i + 1;
    if (d < 1e-4 + 1e-5 * t) {
      h.hit = true;
      break;
    }
    t += d;
  }
  h.t = t;
  return h;
}

vec3 sdfNormal(vec3 p, float t) {
  // Tetrahedral central differences: four evaluations.
  float e = 2e-4 + 1e-4 * t * camUp.w / viewport.y;
  vec2 k = vec2(1.0, -1.0);
  return normalize(k.xyy * sceneSdf(p + k.xyy * e).x + k.yyx * sceneSdf(p + k.yyx * e).x +
                   k.yxy * sceneSdf(p + k.yxy * e).x + k.xxx * sceneSdf(p + k.xxx * e).x);
}

// Soft shadow towards l from the objects (Quilez's improved penumbra estimate):
// 1 = lit, 0 = umbra; k sets the penumbra's sharpness.
float sdfSoftShadow(vec3 ro, vec3 l, float k) {
  vec2 span = sdfBounds(ro, l);
  if (span.y <= span.x) return 1.0;
  const float tMin = 1e-3;
  float res = 1.0, t = max(span.x, tMin), prev = 1e20;
  for (int i = 0; i < 96 && t < span.y; ++i) {
    float h = sceneSdf(ro + l * t).x;
    if (h < 1e-4) return 0.0;
    // Closest approach between the last two spheres, at tc along the ray, passing at d.
    // One at or behind the ray's start is the surface the ray leaves, not an occluder.
    float y = h * h / (2.0 * prev);
    float tc = t - y;
    if (tc > tMin) res = min(res, k * sqrt(max(h * h - y * y, 0.0)) / tc);
    else res = min(res, k * h / t);
    prev = h;
    t += h;
  }
  return clamp(res, 0.0, 1.0);
}
