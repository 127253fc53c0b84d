// Point and spot lights. Radiant intensity falls off as 1/d^2, windowed to reach zero
// at each light's range (Karis 2013, "Real shading in Unreal Engine 4"), so that a
// light costs nothing beyond it; a spot fades smoothly between its inner and outer
// angles. lighting/surface.glsl shades them with the sun, in one loop, through the
// visibility of lighting/shadows.glsl.

#include "common/ids.glsl"

// Fields documented in struct LightUniforms (src/render/frame_uniforms.h).
layout(std140, binding = kBindingLights) uniform Lights {
  ivec4 lightCount;
  vec4 lightPositionRange[kMaxLights];
  vec4 lightIntensity[kMaxLights];
  vec4 lightSpotDirection[kMaxLights];
  vec4 lightSpotScaleOffset[kMaxLights];
};

// Light i as seen from p: its unit direction l, distance and the radiance it brings
// (before the cosine). False when p is beyond its range or outside its cone.
struct LightSample {
  vec3 l;
  float distance;  // metres
  vec3 radiance;
};

bool sampleLight(int i, vec3 p, out LightSample s) {
  vec3 toLight = lightPositionRange[i].xyz - p;
  float d2 = max(dot(toLight, toLight), 1e-8);
  float x2 = d2 / (lightPositionRange[i].w * lightPositionRange[i].w);
  if (x2 >= 1.0) return false;
  s.distance = sqrt(d2);
  s.l = toLight / s.distance;
  float window = (1.0 - x2 * x2) * (1.0 - x2 * x2);
  float cone = clamp(dot(-s.l, lightSpotDirection[i].xyz) * lightSpotScaleOffset[i].x + lightSpotScaleOffset[i].y, 0.0, 1.0);
  if (cone <= 0.0) return false;
  s.radiance = lightIntensity[i].rgb * (window * cone * cone / max(d2, 1e-4));
  return true;
}
