#version 450 core
// The viewer's display pass: the accumulated samples, averaged per pixel, exposed and put through
// the display transform of common/tonemap.glsl, the same source the headless path's CPU
// transform compiles (src/core/tonemap.cpp). Bilinear upscale from the render
// resolution to the window.
#include "common/ids.glsl"
#include "common/tonemap.glsl"
layout(binding = kUnitDisplayInput) uniform sampler2D uAccum;     // rgb: summed samples; a: their count
layout(binding = kUnitDisplayPreview) uniform sampler2D uPreview;  // summed samples of the last moving frame
layout(location = 0) uniform float uPreviewInvSamples;  // 1 / its sample count; 0: no preview
layout(location = 1) uniform float uExposureScale;
layout(location = 2) uniform int uToneMap;   // kToneMap* (common/ids.glsl)
layout(location = 3) uniform vec2 uWindow;    // pixels
layout(location = 4) uniform vec2 uRegion;    // rendered part of the accumulation texture, in [0,1]^2
layout(location = 5) uniform int uInputIsMean;  // 1: uAccum's rgb is the pixel's value (a reprojected
                                                // frame, render/reprojection.h), its alpha no count

layout(location = 0) out vec4 outColour;

void main() {
  vec2 uv = gl_FragCoord.xy / uWindow * uRegion;
  // Each pixel's own mean: the refinement adds samples a few tiles at a time, so pixels
  // differ by one in their counts. Where the first full-size sample has not arrived yet,
  // the last moving frame stands in.
  vec4 sum = texture(uAccum, uv);
  vec3 c = uInputIsMean != 0 ? sum.rgb
           : sum.a > 0.5     ? sum.rgb / sum.a
                             : texture(uPreview, gl_FragCoord.xy / uWindow).rgb * uPreviewInvSamples;
  outColour = vec4(displayTransform(c * uExposureScale, uToneMap), 1.0);
}
