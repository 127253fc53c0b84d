#version 450 core
// The landscape pass: one primary ray per pixel and sample, against the heightfield,
// shaded and fogged; the sky where it misses. Output 0 accumulates radiance additively
// over samples; output 1 (HAS_AUX_OUTPUT) records the centre ray's hit for stats and
// accuracy checks.
#include "common/frame.glsl"
#include "common/math.glsl"
#include "terrain/heightfield.glsl"
#include "terrain/march.glsl"
#include "sky/cubemap.glsl"
#include "lighting/fog.glsl"
#if defined(HAS_SDF)
#include "sdf/scene.glsl"
#include "lighting/object_shading.glsl"
#endif
#include "lighting/terrain_shading.glsl"

layout(location = 0) out vec4 outRadiance;
#if defined(HAS_AUX_OUTPUT)
layout(location = 1) out vec4 outAux;  // x = terrain hit t (metres) or -1; y = steps; z = 1 if budget ran out;
                                       // w = SDF object hit t or -1
#endif

void main() {
  vec2 pixel = gl_FragCoord.xy - 0.5 + viewport.zw;  // gl_FragCoord is the pixel centre
  vec2 ndc = pixel / viewport.xy * 2.0 - 1.0;
  vec3 rd = normalize(camForward.xyz + camRight.xyz * (ndc.x * camRight.w) + camUp.xyz * (ndc.y * camUp.w));
  vec3 ro = vec3(0.0);
  // Derivatives for the sky's trilinear/anisotropic lookup, in uniform control flow.
  vec3 rdDx = dFdx(rd), rdDy = dFdy(rd);

  TerrainHit hit = marchTerrain(ro, rd, kBig, march.x);
  vec3 radiance;
  float tFog;
#if defined(HAS_SDF)
  SdfHit object = traceSdf(ro, rd, hit.hit ? hit.t : kBig, 192);
  if (object.hit) {
    vec3 p = ro + rd * object.t;
    radiance = shadeObject(p, sdfNormal(p, object.t), -rd, object.material);
    tFog = object.t;
  } else
#endif
  if (hit.hit) {
    vec3 p = ro + rd * hit.t;
    vec3 n = terrainShadingNormal(hit.cell, hit.uv);
    radiance = shadeTerrain(p, n, -rd, hitFootprint(rd, hit.t, n, rdDx, rdDy));
    tFog = hit.t;
  } else {
    radiance = skyBackground(rd, rdDx, rdDy);
    tFog = 1e6;
  }
#if defined(HAS_FOG)
  radiance = applyFog(radiance, rd, tFog);
#endif
  outRadiance = vec4(radiance, 1.0);
#if defined(HAS_AUX_OUTPUT)
#if defined(HAS_SDF)
  float objectT = object.hit ? object.t : -1.0;
#else
  float objectT = -1.0;
#endif
  outAux = vec4(hit.hit ? hit.t : -1.0, float(hit.steps), (!hit.hit && hit.steps >= march.x) ? 1.0 : 0.0, objectT);
#endif
}
