// The Frame uniform block. Each field is documented once, in struct FrameUniforms
// (src/render/frame_uniforms.h), whose static_asserts pin the std140 layout.
#include "common/ids.glsl"

layout(std140, binding = kBindingFrame) uniform Frame {
  vec4 camRight;
  vec4 camUp;
  vec4 camForward;
  vec4 viewport;
  vec4 terrainMin;
  vec4 terrainMax;
  vec4 terrainGrid;
  vec4 terrainCone;
  ivec4 terrainSize;
  ivec4 march;
  vec4 sunDirection;
  vec4 sunRadiance;
  vec4 fogParams;
  vec4 fogColour;
  vec4 terrainAlbedo;
  vec4 materialFrame;
  vec4 shadowParams;
  ivec4 terrainLevels;
  vec4 terrainLayers;
  vec4 waterLevel;
  vec4 waterColour;
  vec4 airScattering;
  vec4 airHeights;
  vec4 materialRules;
  ivec4 scatterCount;
  vec4 scatterView;
  vec4 scatterShape[kMaxScatterLayers];
  vec4 scatterLook[kMaxScatterLayers];
  vec4 scatterGround[kMaxScatterLayers];
  ivec4 scatterEyeCell[kMaxScatterLayers];
  vec4 scatterEyeOffset[kMaxScatterLayers];
  vec4 cloudShadowFrame;
  vec4 cloudShadowLayer;
  uvec4 frameFeatures;
  vec4 pixelGrid;
  ivec4 scatterTable[kMaxScatterLayers];
};

// The centre of the image pixel this fragment traces: the viewer's interleaved frames
// draw one pixel of each pixelGrid.x-square block (render/reprojection.h).
vec2 imagePixelCentre() { return floor(gl_FragCoord.xy) * pixelGrid.x + pixelGrid.yz + 0.5; }
