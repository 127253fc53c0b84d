// The sky: one cubemap, whatever the scene named (see src/sky/cubemap.h for the
// orientation convention). Background radiance from the full-resolution cube, diffuse
// light from its SH9 irradiance, specular light from the GGX-prefiltered chain with the
// split-sum DFG table (Karis 2013).

#include "common/ids.glsl"

// Fields documented in struct SkyUniforms (src/render/frame_uniforms.h).
layout(std140, binding = kBindingSky) uniform Sky {
  vec4 skySH[9];
  vec4 skyParams;
  vec4 skyRotation;
};

layout(binding = kUnitSkyCube) uniform samplerCube uSky;          // trilinear, seamless (see setSky on anisotropy)
layout(binding = kUnitSkySpecular) uniform samplerCube uSkySpecular;  // mip m = roughness m / (count - 1)
layout(binding = kUnitDfg) uniform sampler2D uDfg;            // (n.v, roughness) -> (A, B)

vec3 sampleSky(vec3 c, float lod) { return textureLod(uSky, c, lod).rgb; }
vec3 sampleSkySpecular(vec3 c, float lod) { return textureLod(uSkySpecular, c, lod).rgb; }

vec3 skyFrame(vec3 d) {
  return vec3(skyRotation.x * d.x + skyRotation.y * d.z, d.y, -skyRotation.y * d.x + skyRotation.x * d.z);
}
// Cube-space lookup direction: GL cube space is left-handed, hence the flipped z.
vec3 cubeLookup(vec3 d) {
  vec3 s = skyFrame(d);
  return vec3(s.x, s.y, -s.z);
}

// Background along d. dDx, dDy are the screen derivatives of d, taken in uniform control
// flow. The level of detail is computed here from the pixel's angular footprint (a face
// texel near the face centre subtends 2 / size radians) rather than by textureGrad,
// whose derivatives projected onto two different faces at a cube edge give a far too
// coarse level there.
vec3 skyBackground(vec3 d, vec3 dDx, vec3 dDy) {
  float footprint = max(length(dDx), length(dDy));
  float lod = log2(max(footprint * float(textureSize(uSky, 0).x) * 0.5, 1e-8));
  vec3 c = sampleSky(cubeLookup(d), max(lod, 0.0)) * skyParams.x;
  // skyParams.y: the disc's visibility through the sky's clouds, 0 when it is not drawn.
  if (skyParams.y > 0.0 && dot(d, sunDirection.xyz) >= sunDirection.w) c += sunRadiance.rgb * (sunRadiance.w * skyParams.y);
  return c;
}

// Radiance along d without derivatives (secondary rays), at the base level.
vec3 skyRadiance(vec3 d) { return sampleSky(cubeLookup(d), 0.0) * skyParams.x; }

vec3 skyIrradianceOverPi(vec3 n) {
  vec3 s = skyFrame(n);
  float x = s.x, y = s.y, z = s.z;
  vec3 e = skySH[0].rgb * 0.282094792 + skySH[1].rgb * (0.488602512 * y) + skySH[2].rgb * (0.488602512 * z) +
           skySH[3].rgb * (0.488602512 * x) + skySH[4].rgb * (1.092548431 * x * y) +
           skySH[5].rgb * (1.092548431 * y * z) + skySH[6].rgb * (0.315391565 * (3.0 * z * z - 1.0)) +
           skySH[7].rgb * (1.092548431 * x * z) + skySH[8].rgb * (0.546274215 * (x * x - y * y));
  return max(e, vec3(0.0)) * skyParams.x;
}

vec3 skySpecular(vec3 r, float roughness) {
  return sampleSkySpecular(cubeLookup(r), roughness * (skyParams.z - 1.0)) * skyParams.x;
}

vec2 skyDfg(float nv, float roughness) { return texture(uDfg, vec2(nv, roughness)).rg; }
