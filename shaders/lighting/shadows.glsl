// Visibility of a light from a surface point, shared by the sun, the point and spot
// lights, the terrain and the objects: a hard shadow through the same terrain intersector
// as the primary rays (for the sun, with HAS_SHADOW_MAP, the baked height map of
// terrain/sun_shadow.h beyond the first cells: sunMap), the trees' hard shadow
// (terrain/trees.glsl), then the objects' soft shadow (Quilez's penumbra estimate, whose
// sharpness k is the light's distance over its radius, or 1 / tan of the sun's angular
// radius). The ray starts off the surface by minBias metres plus an offset that grows
// with distance from the eye, where float positions are coarser, and ends at reach.
const float kSunMapExactCells = 2.0;

float lightVisibility(vec3 p, vec3 n, vec3 l, float reach, float k, float minBias, bool terrainShadows,
                      bool sunMap) {
  vec3 o = p + n * (minBias + 2e-5 * length(p));
  // With the map, the ray is traced exactly over its first kSunMapExactCells cells, where
  // the map's interpolation between samples would draw the surface's own terminator as
  // a sawtooth, and the map answers for the rest; beyond the map's rectangle the rest is
  // traced too. One marchTerrain call site, so that it is compiled once.
  sunMap = sunMap && ON_SHADOW_MAP;
  float tSplit = sunMap ? min(reach, kSunMapExactCells * min(terrainGrid.z, terrainGrid.w) /
                                         max(length(l.xz), 1e-4))
                        : reach;
  for (int part = 0; terrainShadows && part < 2; ++part) {
    float t0 = part == 0 ? 0.0 : tSplit;
    // A shadow ray that ran out of steps found no way through: it must not leak light.
    TerrainHit blocker = marchTerrain(o + l * t0, l, (part == 0 ? tSplit : reach) - t0, march.z, false);
    if (blocker.hit || blocker.exhausted) return 0.0;
    if (part == 1 || tSplit >= reach) break;
    bool overMap;
    if (sunShadowedByMap(o + l * tSplit, overMap)) return 0.0;
    if (overMap) break;
  }
  if (treeShadowed(o, l, reach)) return 0.0;
#if defined(HAS_SDF)
  return sdfSoftShadow(o, l, k, reach);
#else
  return 1.0;
#endif
}
