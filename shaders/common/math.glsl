// Small shared helpers.
const float kPi = 3.14159265358979;
const float kBig = 1e30;

// 1/v per component, with zero components sent to +-kBig rather than inf, so that
// products with zero stay finite (no NaN for axis-aligned rays).
vec2 safeInverse(vec2 v) {
  return vec2(abs(v.x) > 1e-20 ? 1.0 / v.x : (v.x >= 0.0 ? kBig : -kBig),
              abs(v.y) > 1e-20 ? 1.0 / v.y : (v.y >= 0.0 ? kBig : -kBig));
}
vec3 safeInverse(vec3 v) {
  return vec3(safeInverse(v.xy), abs(v.z) > 1e-20 ? 1.0 / v.z : (v.z >= 0.0 ? kBig : -kBig));
}

// Slab test; returns (tEnter, tExit), tEnter > tExit for a miss.
vec2 rayBox(vec3 ro, vec3 invRd, vec3 bmin, vec3 bmax) {
  vec3 t0 = (bmin - ro) * invRd;
  vec3 t1 = (bmax - ro) * invRd;
  vec3 tn = min(t0, t1);
  vec3 tf = max(t0, t1);
  return vec2(max(max(tn.x, tn.y), tn.z), min(min(tf.x, tf.y), tf.z));
}

// Rec. 709 luminance of linear RGB (core/tonemap.h kRec709Luminance).
float luminance709(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

float maxOf(vec4 v) { return max(max(v.x, v.y), max(v.z, v.w)); }
