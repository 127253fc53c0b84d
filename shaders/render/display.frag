#version 450 core
// The viewer's display pass: the accumulated samples, averaged, exposed, tone mapped
// (ACES fit, Narkowicz 2015) and sRGB-encoded, the same formulas as the headless
// path's CPU display transform (src/core/tonemap.cpp). Bilinear upscale from the
// render resolution to the window.
#include "common/ids.glsl"
layout(binding = kUnitDisplayInput) uniform sampler2D uAccum;
layout(location = 0) uniform float uInvSamples;
layout(location = 1) uniform float uExposureScale;
layout(location = 2) uniform int uToneMap;   // 0 = ACES, 1 = linear
layout(location = 3) uniform vec2 uWindow;    // pixels
layout(location = 4) uniform vec2 uRegion;    // rendered part of the accumulation texture, in [0,1]^2

layout(location = 0) out vec4 outColour;

float aces(float x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
float srgb(float x) {
  x = clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

void main() {
  vec2 uv = gl_FragCoord.xy / uWindow * uRegion;
  vec3 c = texture(uAccum, uv).rgb * (uInvSamples * uExposureScale);
  if (uToneMap == 0) c = vec3(aces(c.r), aces(c.g), aces(c.b));
  outColour = vec4(srgb(c.r), srgb(c.g), srgb(c.b), 1.0);
}
