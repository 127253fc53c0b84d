// Per-frame uniforms. Mirrors struct FrameUniforms in src/render/frame_uniforms.h
// (std140; every member a vec4/ivec4 so the two layouts agree by construction, and
// static_asserts there pin each offset). All positions are camera-relative metres.
layout(std140, binding = 0) uniform Frame {
  vec4 camRight;     // xyz unit; w = tan(fovY/2) * aspect
  vec4 camUp;        // xyz unit; w = tan(fovY/2)
  vec4 camForward;   // xyz unit; w = camera world height, metres (for fog)
  vec4 viewport;     // x,y = image size, pixels; z,w = sub-pixel jitter in [0,1)
  vec4 terrainMin;   // xyz = bounding box min; w = height of sample value 0
  vec4 terrainMax;   // xyz = bounding box max; w = metres per unit sample value
  vec4 terrainGrid;  // xy = x,z of sample (0,0); zw = cell size along x,z, metres
  vec4 terrainCone;  // x = metres of horizontal per (cone ratio * metre of height); y = 1 when a cone map is bound
  ivec4 terrainSize; // xy = samples along x,z; zw = cells along x,z
  ivec4 march;       // x = primary step budget; y = sample index; z = secondary step budget; w = max bounces
  vec4 sunDirection; // xyz unit, towards the sun; w = cos(angular radius)
  vec4 sunRadiance;  // rgb = irradiance at normal incidence; w = disc radiance scale (1/sr)
  vec4 fogParams;    // x = density at camera height, 1/m; y = height falloff, 1/m
  vec4 fogColour;    // rgb in-scattered radiance
  vec4 terrainAlbedo; // rgb constant albedo; w = 1 when the scene fixes it (else slope/height palette)
  vec4 materialFrame; // x = 1 / texture tile size, 1/m; yzw = camera world position modulo 256 tiles, metres
  vec4 shadowParams;  // x = sharpness k of the sun's soft object shadows, 1 / tan(angular radius)
};
