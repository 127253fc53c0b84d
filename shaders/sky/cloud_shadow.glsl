// The procedural sky's clouds on the ground: the layer's transmittance towards the sun,
// baked into a map over a square of the ground (sky/clouds.h bakeCloudShadowMap: the
// layer taken as flat, marched along the sun through its thickness) and read where a
// point's ray to the sun crosses the layer's base. Mipmapped, and read at the level of
// the pixel's footprint so that distant patches do not alias; beyond the square, the
// last level (the layer's mean transmittance).
#if defined(HAS_CLOUD_SHADOWS)
layout(binding = kUnitCloudShadow) uniform sampler2D uCloudShadow;
#endif

// p: a camera-relative point; toSun: unit, world.
float cloudTransmittance(vec3 p, vec3 toSun) {
#if defined(HAS_CLOUD_SHADOWS)
  if (!ON_CLOUD_SHADOWS || toSun.y <= 0.0) return 1.0;
  float base = cloudShadowFrame.w;
  vec2 q = p.xz + toSun.xz / max(toSun.y, cloudShadowLayer.y) * (base - p.y);
  vec2 uv = (q - cloudShadowFrame.xy) * cloudShadowFrame.z;
  bool inside = all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
  float lod = inside ? log2(max(length(p) * cloudShadowLayer.z, 1.0)) : 16.0;
  float t = textureLod(uCloudShadow, inside ? uv : vec2(0.5), lod).r;
  // A point inside the layer has only the part above it in the way; one above, none.
  return mix(t, 1.0, clamp((p.y - base) / cloudShadowLayer.x, 0.0, 1.0));
#else
  return 1.0;
#endif
}
