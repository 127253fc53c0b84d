#version 450 core
// The viewer's display pass: the accumulated samples, averaged, exposed and put through
// the display transform of common/tonemap.glsl, the same source the headless path's CPU
// transform compiles (src/core/tonemap.cpp). Bilinear upscale from the render
// resolution to the window.
#include "common/ids.glsl"
#include "common/tonemap.glsl"
layout(binding = kUnitDisplayInput) uniform sampler2D uAccum;
layout(location = 0) uniform float uInvSamples;
layout(location = 1) uniform float uExposureScale;
layout(location = 2) uniform int uToneMap;   // kToneMap* (common/ids.glsl)
layout(location = 3) uniform vec2 uWindow;    // pixels
layout(location = 4) uniform vec2 uRegion;    // rendered part of the accumulation texture, in [0,1]^2

layout(location = 0) out vec4 outColour;

void main() {
  vec2 uv = gl_FragCoord.xy / uWindow * uRegion;
  vec3 c = texture(uAccum, uv).rgb * (uInvSamples * uExposureScale);
  outColour = vec4(displayTransform(c, uToneMap), 1.0);
}
