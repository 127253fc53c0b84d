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

// Reflected radiance towards v (unit, towards the eye).
vec3 shadeSurface(Surface s, vec3 v) {
  float nv = clamp(dot(s.n, v), 1e-4, 1.0);
  vec2 dfg = skyDfg(nv, s.roughness);
  vec3 specularAlbedo = s.f0 * dfg.x + dfg.y;
  vec3 base = s.albedo * (1.0 - max(specularAlbedo.r, max(specularAlbedo.g, specularAlbedo.b)));
  vec3 ambient = (base * skyIrradianceOverPi(s.n) + specularAlbedo * skySpecular(reflect(-v, s.n), s.roughness)) *
                 ambientOcclusion(s.p, s.n, s.onTerrain);
  float cosSun = dot(s.n, sunDirection.xyz);
  vec3 direct = vec3(0.0);
  if (cosSun > 0.0) {
    float vis = sunVisibility(s.p, s.n, s.onTerrain ? 0.02 : 0.01);
    direct = (base * (cosSun / kPi) + ggxSpecular(s.n, v, sunDirection.xyz, s.f0, s.roughness)) * sunRadiance.rgb * vis;
  }
#if defined(HAS_LIGHTS)
  direct += shadeLights(s.p, s.n, v, base, s.f0, s.roughness);
#endif
  return direct + ambient;
}
