// Visibility of a light from a surface point, shared by the sun, the point and spot
// lights, the terrain and the objects: a hard shadow through the same terrain intersector
// as the primary rays, then the objects' soft shadow (Quilez's penumbra estimate, whose
// sharpness k is the light's distance over its radius, or 1 / tan of the sun's angular
// radius). The ray starts off the surface by minBias metres plus an offset that grows
// with distance from the eye, where float positions are coarser, and ends at reach.
float lightVisibility(vec3 p, vec3 n, vec3 l, float reach, float k, float minBias, bool terrainShadows) {
  vec3 o = p + n * (minBias + 2e-5 * length(p));
  if (terrainShadows) {
    // A shadow ray that ran out of steps found no way through: it must not leak light.
    TerrainHit blocker = marchTerrain(o, l, reach, march.z);
    if (blocker.hit || blocker.exhausted) return 0.0;
  }
#if defined(HAS_SDF)
  return sdfSoftShadow(o, l, k, reach);
#else
  return 1.0;
#endif
}
