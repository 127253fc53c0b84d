#version 450 core
// GGX prefiltering of the sky cubemap for the split-sum specular term, by filtered
// importance sampling (Krivanek & Colbert, "Real-time Shading with Filtered Importance
// Sampling", EGSR 2008; Karis 2013): each sample reads the source's mip chain at the
// level whose texel covers the sample's share of the lobe, which removes the noise of
// plain importance sampling with few samples. Works in cube space (the lobe is
// symmetric, so the world/cube handedness flip commutes with it). N = V = R.
#include "common/ids.glsl"
#include "common/math.glsl"

layout(binding = kUnitPrefilterInput) uniform samplerCube uSource;
layout(location = 0) uniform int uFace;
layout(location = 1) uniform float uRoughness;
layout(location = 2) uniform float uSourceSize;  // texels along a face edge, mip 0
layout(location = 3) uniform int uSamples;
layout(location = 4) uniform float uTargetSize;

layout(location = 0) out vec4 outColour;

vec3 cubeDirection(int face, vec2 st) {
  vec2 ab = st * 2.0 - 1.0;
  if (face == 0) return vec3(1.0, -ab.y, -ab.x);
  if (face == 1) return vec3(-1.0, -ab.y, ab.x);
  if (face == 2) return vec3(ab.x, 1.0, ab.y);
  if (face == 3) return vec3(ab.x, -1.0, -ab.y);
  if (face == 4) return vec3(ab.x, -ab.y, 1.0);
  return vec3(-ab.x, -ab.y, -1.0);
}

vec2 hammersley(uint i, uint n) {
  uint bits = bitfieldReverse(i);
  return vec2(float(i) / float(n), float(bits) * 2.3283064365386963e-10);
}

void main() {
  vec2 st = gl_FragCoord.xy / uTargetSize;
  st.y = 1.0 - st.y;  // framebuffer rows run bottom-up; face rows run top-down
  vec3 n = normalize(cubeDirection(uFace, st));
  vec3 up = abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 tx = normalize(cross(up, n));
  vec3 ty = cross(n, tx);
  float a = uRoughness * uRoughness;
  float a2 = a * a;
  float texelSolidAngle = 4.0 * kPi / (6.0 * uSourceSize * uSourceSize);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  for (int i = 0; i < uSamples; ++i) {
    vec2 xi = hammersley(uint(i), uint(uSamples));
    float phi = 2.0 * kPi * xi.x;
    float cosTheta = sqrt((1.0 - xi.y) / (1.0 + (a2 - 1.0) * xi.y));
    float sinTheta = sqrt(1.0 - cosTheta * cosTheta);
    vec3 h = tx * (sinTheta * cos(phi)) + ty * (sinTheta * sin(phi)) + n * cosTheta;
    vec3 l = 2.0 * dot(n, h) * h - n;
    float nl = dot(n, l);
    if (nl <= 0.0) continue;
    // pdf of l with N = V: D(h) / 4.
    float nh = max(cosTheta, 0.0);
    float d = a2 / (kPi * pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
    float pdf = d / 4.0;
    float sampleSolidAngle = 1.0 / (float(uSamples) * pdf + 1e-6);
    float lod = uRoughness == 0.0 ? 0.0 : max(0.5 * log2(sampleSolidAngle / texelSolidAngle) + 1.0, 0.0);
    sum += textureLod(uSource, l, lod).rgb * nl;
    weight += nl;
  }
  outColour = vec4(sum / max(weight, 1e-6), 1.0);
}
