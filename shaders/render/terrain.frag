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
#endif
#include "lighting/ao.glsl"
#include "lighting/shadows.glsl"
#include "lighting/brdf.glsl"
#if defined(HAS_LIGHTS)
#include "lighting/lights.glsl"
#endif
#include "lighting/surface.glsl"
#include "lighting/terrain_shading.glsl"
#if defined(HAS_SDF)
#include "lighting/object_shading.glsl"
#endif

layout(location = 0) out vec4 outRadiance;
#if defined(HAS_AUX_OUTPUT)
layout(location = 1) out vec4 outAux;  // x = terrain hit t (metres) or -1; y = steps; z = 1 if budget ran out;
                                       // w = SDF object hit t or -1
#endif

// A per-pixel, per-sample uniform number in [0, 1) (Hoskins' hash without sine): picks
// reflection or refraction at glass, so that the progressive average converges to the
// Fresnel-weighted sum.
float hash13(vec3 p) {
  p = fract(p * 0.1031);
  p += dot(p, p.zyx + 31.32);
  return fract((p.x + p.y) * p.z);
}

void main() {
  vec2 pixel = gl_FragCoord.xy - 0.5 + viewport.zw;  // gl_FragCoord is the pixel centre
  vec2 ndc = pixel / viewport.xy * 2.0 - 1.0;
  vec3 rd = normalize(camForward.xyz + camRight.xyz * (ndc.x * camRight.w) + camUp.xyz * (ndc.y * camUp.w));
  vec3 ro = vec3(0.0);
  // Derivatives for the sky's and the textures' filtering, in uniform control flow.
  vec3 rdDx = dFdx(rd), rdDy = dFdy(rd);

  // An iterative bounce loop: mirrors reflect, glass reflects or refracts (by Fresnel,
  // one branch per sample), anything else ends the path. march.w bounds the bounces; a
  // refraction takes two iterations, in and out of the glass, so that the normal is
  // computed at one call site (GLSL inlines every call, and each copy of the scene's
  // distance costs time in every pixel).
  vec3 radiance = vec3(0.0), throughput = vec3(1.0);
  TerrainHit primary = terrainMiss(0);
  float primaryObjectT = -1.0;
  int insideGroup = -1;  // the glass group the path is crossing, or -1
  int insideMaterial = 0;
  int bounce = 0;
  for (int iteration = 0; iteration <= 2 * march.w + 1 && bounce <= march.w; ++iteration) {
    vec3 segment = vec3(0.0);
    float tSegment;
    Surface surface;
    bool opaque = false;
    // Inside glass, only across it to where the ray leaves; else terrain, then objects.
    bool exiting = insideGroup >= 0;
    TerrainHit hit = exiting ? terrainMiss(0) : marchTerrain(ro, rd, kBig, bounce == 0 ? march.x : march.z);
#if defined(HAS_SDF)
    SdfHit object = traceSdf(ro, rd, hit.hit ? hit.t : kBig, exiting ? 160 : 192, insideGroup);
    if (exiting) {
      object.group = insideGroup;
      object.material = insideMaterial;
    }
#endif
    if (iteration == 0) primary = hit;
#if defined(HAS_SDF)
    if (iteration == 0 && object.hit) primaryObjectT = object.t;
    if (object.hit || exiting) {
      vec3 p = ro + rd * object.t;
      vec3 n = sdfNormal(p, object.t, object.group);
      float bias = 2e-3 + 2e-5 * length(p);
      float ior = materialAlbedo[object.material].w;
      if (exiting) {
        // Out of the glass (total internal reflection leaves along the reflected
        // direction, to be traced inside again).
        vec3 outDir = refract(rd, -n, ior);
        if (dot(outDir, outDir) < 1e-8) {
          ro = p - n * bias;
          rd = reflect(rd, -n);
          ++bounce;
          continue;
        }
        ro = p + n * bias;
        rd = normalize(outDir);
        insideGroup = -1;
        ++bounce;
        continue;
      }
      int type = int(materialEmission[object.material].w + 0.5);
      if ((type == 3 || type == 4) && bounce < march.w) {
        // Fog over the segment so far, then continue along the new direction.
        radiance += throughput * fogInscattered(ro, rd, object.t);
        throughput *= fogTransmittance(ro, rd, object.t) * materialAlbedo[object.material].rgb;
        float cosi = clamp(-dot(rd, n), 0.0, 1.0);
        float f0 = (ior - 1.0) * (ior - 1.0) / ((ior + 1.0) * (ior + 1.0));
        float fresnel = f0 + (1.0 - f0) * pow(1.0 - cosi, 5.0);
        if (type == 3 || hash13(vec3(gl_FragCoord.xy, float(march.y * 8 + bounce))) < fresnel) {
          ro = p + n * bias;
          rd = reflect(rd, n);
          ++bounce;
          continue;
        }
        // Into the glass. The march stops up to its tolerance outside the surface:
        // start the inside trace that far plus the bias below it.
        rd = refract(rd, n, 1.0 / ior);
        ro = p - n * (sdfHitTolerance(object.t) + bias);
        insideGroup = object.group;
        insideMaterial = object.material;
        continue;
      }
      tSegment = object.t;
      if (type >= 2) {
        // Emissive, or a mirror or glass at the last bounce: what they would reflect.
        segment = type == 2 ? materialEmission[object.material].rgb
                            : skyRadiance(reflect(rd, n)) * materialAlbedo[object.material].rgb;
      } else {
        surface = objectSurface(p, n, object.material, object.group,
                                iteration == 0 ? hitFootprint(rd, object.t, n, rdDx, rdDy) : Footprint(vec3(0.0), vec3(0.0)));
        opaque = true;
      }
    } else
#endif
    if (hit.hit) {
      vec3 p = ro + rd * hit.t;
      vec3 n = terrainShadingNormal(hit.cell, hit.uv);
      // Secondary rays have no screen footprint here: their textures are read at the
      // finest level.
      surface = terrainSurface(p, n, iteration == 0 ? hitFootprint(rd, hit.t, n, rdDx, rdDy) : Footprint(vec3(0.0), vec3(0.0)));
      opaque = true;
      tSegment = hit.t;
    } else {
      segment = iteration == 0 ? skyBackground(rd, rdDx, rdDy) : skyRadiance(rd);
      tSegment = 1e6;
    }
    // One call site: the shading (its shadow rays, AO and lights) is compiled once.
    if (opaque) segment = shadeSurface(surface, -rd);
    radiance += throughput * (segment * fogTransmittance(ro, rd, tSegment) + fogInscattered(ro, rd, tSegment));
    break;
  }
  outRadiance = vec4(radiance, 1.0);
#if defined(HAS_AUX_OUTPUT)
  outAux = vec4(primary.hit ? primary.t : -1.0, float(primary.steps),
                (!primary.hit && primary.steps >= march.x) ? 1.0 : 0.0, primaryObjectT);
#endif
}
