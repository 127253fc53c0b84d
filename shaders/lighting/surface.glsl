// One shading model for every opaque surface, terrain and objects alike, so that the
// costly parts (shadow rays, AO, the lights) are compiled once: a Lambertian base under
// a GGX specular layer (lighting/brdf.glsl). The sky lights the base through SH9
// irradiance and the layer through the prefiltered cube with the split-sum DFG; the base
// is weighted by what the layer does not reflect, so that the two add up to at most the
// incoming light (a white furnace stays white). The sun and the point and spot lights
// light both, through the shadow rays of lighting/shadows.glsl and lighting/lights.glsl.

struct Surface {
  vec3 p;           // camera-relative position, metres
  vec3 n;           // unit shading normal
  vec3 albedo;      // the base's diffuse albedo (0 for metals)
  vec3 f0;          // the specular layer's reflectance at normal incidence
  float roughness;  // perceptual, [0, 1]
  bool onTerrain;   // AO: the heightfield's horizons as well as the objects
};

// Edge-adaptive antialiasing's signal (render/terrain.frag, HAS_ADAPTIVE): where the
// caller sets gPlainAlbedo (r >= 0), shadeSurface shades the surface a second time with
// gPlainNormal and gPlainAlbedo, the normal and albedo without the detail that is
// filtered by footprint (material textures, colour map, micro-relief), under the same
// shadows and AO, into gPlainRadiance; and resets gPlainAlbedo.
#if defined(HAS_ADAPTIVE)
const bool kPlainShading = true;
#else
const bool kPlainShading = false;
#endif
vec3 gPlainNormal = vec3(0.0, 1.0, 0.0);
vec3 gPlainAlbedo = vec3(-1.0);
vec3 gPlainRadiance = vec3(0.0);

// The ambient light of a base of albedo `base` under a specular layer, unoccluded.
vec3 skyAmbient(vec3 n, vec3 v, vec3 base, vec3 specularAlbedo, float roughness) {
  return base * skyIrradianceOverPi(n) + specularAlbedo * skySpecular(reflect(-v, n), roughness);
}

// Reflected radiance towards v (unit, towards the eye).
vec3 shadeSurface(Surface s, vec3 v) {
  float nv = clamp(dot(s.n, v), 1e-4, 1.0);
  vec2 dfg = skyDfg(nv, s.roughness);
  vec3 specularAlbedo = s.f0 * dfg.x + dfg.y;
  float layer = 1.0 - max(specularAlbedo.r, max(specularAlbedo.g, specularAlbedo.b));
  vec3 base = s.albedo * layer;
  float ao = ambientOcclusion(s.p, s.n, s.onTerrain);
  vec3 ambient = skyAmbient(s.n, v, base, specularAlbedo, s.roughness) * ao;
  bool plain = kPlainShading && gPlainAlbedo.r >= 0.0;
  vec3 plainBase = gPlainAlbedo * layer, plainN = gPlainNormal;
  vec3 plainDirect = vec3(0.0);
  // The sun (i = -1) and every light in one loop, so that the shadow rays are compiled
  // once: the terrain's hard shadow and the objects' soft one.
  vec3 direct = vec3(0.0);
#if defined(HAS_LIGHTS)
  int lights = ON_LIGHTS ? lightCount.x : 0;
#else
  int lights = 0;
#endif
  for (int i = -1; i < lights; ++i) {
    vec3 l = sunDirection.xyz, radiance = sunRadiance.rgb;
    float reach = kBig, k = shadowParams.x;
#if defined(HAS_SHADOWS)
    bool terrainShadows = ON_SHADOWS || i >= 0;
#else
    bool terrainShadows = i >= 0;
#endif
#if defined(HAS_LIGHTS)
    if (i >= 0) {
      LightSample ls;
      if (!sampleLight(i, s.p, ls)) continue;
      l = ls.l;
      radiance = ls.radiance;
      // Stop a radius short of the emitter's surface: the penumbra estimate would
      // darken towards an emissive shell around the light.
      reach = max(ls.distance - 2.0 * lightIntensity[i].w, 0.0);
      // The light's angular radius seen from p is radius / distance.
      k = clamp(ls.distance / max(lightIntensity[i].w, 1e-3), 2.0, 64.0);
    }
#endif
    float nl = dot(s.n, l);
    if (nl <= 0.0) continue;
    if (i < 0) radiance *= cloudTransmittance(s.p, l);
    float vis = lightVisibility(s.p, s.n, l, reach, k, s.onTerrain ? 0.02 : 0.01, terrainShadows, i < 0);
    if (vis <= 0.0) continue;
    direct += (base * (nl / kPi) + ggxSpecular(s.n, v, l, s.f0, s.roughness)) * radiance * vis;
    if (plain)
      plainDirect += (plainBase * (max(dot(plainN, l), 0.0) / kPi) + ggxSpecular(plainN, v, l, s.f0, s.roughness)) *
                     radiance * vis;
  }
  if (plain) {
    gPlainRadiance = plainDirect + skyAmbient(plainN, v, plainBase, specularAlbedo, s.roughness) * ao;
    gPlainAlbedo = vec3(-1.0);
  }
  return direct + ambient;
}
