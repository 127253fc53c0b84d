#version 450 core
// The landscape pass: one primary ray per pixel and sample, against the heightfield and
// the SDF objects, followed through mirrors and glass, shaded and fogged; the sky where
// it misses; the trees of terrain.scatter before all of them. Output 0 accumulates radiance
// additively over samples; output 1 records the centre ray's hit for stats and accuracy
// checks.
#include "common/frame.glsl"
#include "common/math.glsl"
#define real float
#include "common/hash.glsl"
#undef real
#include "terrain/heightfield.glsl"
#include "terrain/march.glsl"
#include "terrain/trees.glsl"
#include "sky/cubemap.glsl"
#include "sky/cloud_shadow.glsl"
#include "lighting/fog.glsl"
// Before any #if: the resolver includes each file once, wherever it first appears, and
// knows nothing of the preprocessor.
#include "sdf/hit.glsl"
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
#include "lighting/tree_shading.glsl"
#include "lighting/terrain_shading.glsl"
#include "lighting/water.glsl"
#if defined(HAS_SDF)
#include "lighting/object_shading.glsl"
#include "render/object_path.glsl"
#else
#include "sdf/no_objects.glsl"
#endif

layout(location = 0) out vec4 outRadiance;
layout(location = 1) out vec4 outAux;  // x = terrain (or nearer crown) hit t, metres, or -1; y = steps; z = 1 if budget ran out;
                                       // w = SDF object hit t or -1
#if defined(HAS_AOV)
// The centre ray's first surface, for the AOVs: world normal, w = the object's group or
// -1 on the terrain, -2 for the sky; albedo, w = the object's material or -1.
layout(location = 2) out vec4 outAovNormal;
layout(location = 3) out vec4 outAovAlbedo;
#endif

#if defined(HAS_ADAPTIVE)
// Adaptive sampling (src/render/adaptive.h): the depth test, before shading, stops the
// pixels that have converged (by whole 2x2 quads). Output 0's w sums the squared
// luminance that judges them.
layout(early_fragment_tests) in;
const bool kSumSquaredLuminance = true;
// The radiance without the terrain's detail that is filtered by footprint (its textures,
// colour map and micro-relief: lighting/surface.glsl gPlainRadiance), which
// edge-adaptive antialiasing judges on the first sample (render.aa_contrast): one sample
// already filters that detail over the pixel, so its contrast is no edge. w: the first
// surface's id (as the AOVs'), so that a silhouette is an edge whatever the colours.
layout(location = 4) out vec4 outEdgeSignal;
#else
const bool kSumSquaredLuminance = false;
#endif

void main() {
  vec2 pixel = imagePixelCentre() - 0.5 + viewport.zw;
  vec2 ndc = pixel / viewport.xy * 2.0 - 1.0;
  vec3 rd = normalize(camForward.xyz + camRight.xyz * (ndc.x * camRight.w) + camUp.xyz * (ndc.y * camUp.w));
  vec3 ro = vec3(0.0);
  // Derivatives for the sky's and the textures' filtering, in uniform control flow, per
  // image pixel (a quad of an interleaved frame spans pixelGrid.x of them).
  vec3 rdDx = dFdx(rd) / pixelGrid.x, rdDy = dFdy(rd) / pixelGrid.x;

  // An iterative bounce loop (render/object_path.glsl says what objects do to the path).
  // march.w bounds the bounces; a refraction takes two iterations, in and out of the glass.
  vec3 radiance = vec3(0.0), throughput = vec3(1.0);
  TerrainHit primary = terrainMiss(0);
  SdfHit primaryObject = SdfHit(false, kBig, 0, 0, 0);
  vec3 primaryRd = rd;
  float primaryObjectT = -1.0;
  float primaryTreeT = -1.0;  // a crown nearer than the terrain (terrain/trees.glsl)
  TreeHit primaryTree = treeMiss();
  int insideGroup = -1;  // the glass group the path is crossing, or -1
  int insideMaterial = 0;
  int bounce = 0;
  vec3 pendingGlint = vec3(0.0);  // the sun's glint on water, if the reflection reaches the sky
  vec3 edgeDelta = vec3(0.0);  // the edge signal less the radiance
  for (int iteration = 0; iteration <= 2 * march.w + 1 && bounce <= march.w; ++iteration) {
    vec3 segment = vec3(0.0);
    vec3 glint = pendingGlint;
    pendingGlint = vec3(0.0);
    float tSegment;
    Surface surface;
    bool opaque = false;
    bool sky = false;
    // Inside glass, only across it to where the ray leaves; else terrain, then objects.
    bool exiting = insideGroup >= 0;
    TerrainHit hit = exiting ? terrainMiss(0) : marchTerrain(ro, rd, kBig, bounce == 0 ? march.x : march.z, true);
    SdfHit object = traceObjects(ro, rd, hit.hit ? hit.t : kBig, exiting ? 160 : 192, insideGroup);
    float tWater = exiting ? kBig : waterSurfaceT(ro, rd);
    // Trees before everything else the ray meets (none inside glass).
    TreeHit tree = exiting ? treeMiss()
                           : traceTrees(ro, rd, min(tWater, object.hit ? object.t : (hit.hit ? hit.t : kBig)),
                                        bounce == 0 ? march.x : march.z);
    if (iteration == 0 && tree.hit) {
      primaryTreeT = tree.t;
      primaryTree = tree;
    }
    if (exiting) {
      object.group = insideGroup;
      object.material = insideMaterial;
    }
    if (iteration == 0) primary = hit;
    if (iteration == 0 && object.hit) {
      primaryObjectT = object.t;
      primaryObject = object;
    }
    if (tree.hit) {
      surface = treeSurface(tree, ro, rd);
      opaque = true;
      tSegment = tree.t;
    } else if (tWater < (object.hit ? object.t : (hit.hit ? hit.t : kBig))) {
      if (waterInteraction(tWater, iteration, rdDx, rdDy, ro, rd, radiance, throughput, bounce, pendingGlint,
                           segment, tSegment) == kPathContinues)
        continue;
    } else if (object.hit || exiting) {
      int next = objectInteraction(object, exiting, iteration, rdDx, rdDy, ro, rd, radiance, throughput,
                                   bounce, insideGroup, insideMaterial, surface, segment, tSegment);
      if (next == kPathContinues) continue;
      opaque = next == kPathOpaque;
    } else if (hit.hit) {
      vec3 p = ro + rd * hit.t;
      // Secondary rays have no screen footprint here: their textures are read at the
      // finest level.
      Footprint f = iteration == 0 ? terrainFootprint(hit, rd, rdDx, rdDy) : Footprint(vec3(0.0), vec3(0.0));
      vec3 n = terrainShadingNormal(hit, f), plainAlbedo;
      surface = terrainSurface(p, n, f, plainAlbedo);
      if (kPlainShading && iteration == 0) {
        gPlainNormal = n;
        gPlainAlbedo = plainAlbedo;
      }
      opaque = true;
      tSegment = hit.t;
    } else {
      segment = (iteration == 0 ? skyBackground(rd, rdDx, rdDy) : skyRadiance(rd)) + glint;
      tSegment = 1e6;
      sky = true;
    }
    // One call site: the shading (its shadow rays, AO and lights) is compiled once.
    bool plain = kPlainShading && opaque && iteration == 0 && gPlainAlbedo.r >= 0.0;
    if (opaque) segment = shadeSurface(surface, -rd);
    float underwater = underwaterLength(ro, rd, tSegment);
    segment = throughWater(segment, underwater);
    Media media = mediaAlong(ro, rd, tSegment, !sky);
    radiance += throughput * (segment * media.transmittance + media.inscattered);
    if (plain) edgeDelta = throughput * (throughWater(gPlainRadiance, underwater) - segment) * media.transmittance;
    break;
  }
#if defined(DEBUG_NAN)
  if (any(isnan(radiance)) || any(isinf(radiance))) radiance = vec3(1e4, 0.0, 1e4);
#endif
  // As src/render/adaptive.h weighs it.
  const float luminance = luminance709(radiance);
  outRadiance = vec4(radiance, kSumSquaredLuminance ? luminance * luminance : 1.0);
  // The centre ray's first surface, as the AOVs and the edge signal name it. A crown is
  // traced up to the nearest object or ground, so one that was hit is nearest.
  float firstSurface = primaryTree.hit     ? float(kAovIdTree)
                       : primaryObject.hit ? float(primaryObject.group)
                       : primary.hit       ? float(kAovIdTerrain)
                                           : float(kAovIdSky);
#if defined(HAS_ADAPTIVE)
  outEdgeSignal = vec4(radiance + edgeDelta, firstSurface);
#endif
#if defined(HAS_AOV)
  vec4 aovNormal = vec4(0.0, 0.0, 0.0, firstSurface), aovAlbedo = vec4(0.0, 0.0, 0.0, -1.0);
  if (primaryTree.hit) {
    Surface crown = treeSurface(primaryTree, vec3(0.0), primaryRd);
    aovNormal = vec4(crown.n, firstSurface);
    aovAlbedo = vec4(crown.albedo, float(primaryTree.layer));
  } else if (primaryObject.hit) {
    vec3 n, albedo;
    objectAov(primaryObject, vec3(0.0), primaryRd, n, albedo);
    aovNormal = vec4(n, firstSurface);
    aovAlbedo = vec4(albedo, float(primaryObject.material));
  } else if (primary.hit) {
    vec3 p = primaryRd * primary.t;
    Footprint f = terrainFootprint(primary, primaryRd, rdDx, rdDy);
    vec3 n = terrainShadingNormal(primary, f);
    aovNormal = vec4(n, firstSurface);
    aovAlbedo = vec4(terrainMaterial(p, n, f).albedo, -1.0);
  }
  outAovNormal = aovNormal;
  outAovAlbedo = aovAlbedo;
#endif
  // The landscape's first surface, terrain or crown: what terramarch accuracy checks.
  outAux = vec4(primaryTreeT >= 0.0 ? primaryTreeT : (primary.hit ? primary.t : -1.0), float(primary.steps),
                primary.exhausted ? 1.0 : 0.0, primaryObjectT);
}
