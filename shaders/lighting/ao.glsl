// Ambient occlusion of the sky light.
//  terrainAO: horizon-based (after Bavoil & Sainz's HBAO, on the heightfield rather than
//    a depth buffer): 1 less the mean, over 6 directions, of the sine of the highest
//    terrain elevation seen within 3 and 12 cells, baked at every sample with the
//    material masks (terrain/masks.h skyVisibilityAt) and interpolated bilinearly.
//  sdfAO: 5 samples of the objects' distance along the normal (Quilez), each sample's
//    shortfall h - d weighted and normalised by h, so that it does not depend on scale.

float terrainAO(vec3 p) {
  vec2 uv = ((p.xz - terrainGrid.xy) / terrainGrid.zw + 0.5) / vec2(terrainSize.xy);
  return textureLod(uMasks, uv, 0.0).b;
}

#if defined(HAS_SDF)
float sdfAO(vec3 p, vec3 n, float scaleMetres) {
  // Nothing within reach of the samples: no occlusion, and no object evaluated.
  if (sdfBoundDistance(p, scaleMetres) > scaleMetres) return 1.0;
  float shortfall = 0.0, weight = 0.0, w = 1.0;
  for (int i = 1; i <= 5; ++i) {
    float h = scaleMetres * float(i) / 5.0;
    float d = sceneSdf(p + n * h, h);  // exact only where it shortfalls h
    shortfall += w * clamp((h - d) / h, 0.0, 1.0);
    weight += w;
    w *= 0.75;
  }
  return clamp(1.0 - shortfall / weight, 0.0, 1.0);
}
#endif

// Occlusion of the sky at p: terrain and objects together (1 = open sky).
float ambientOcclusion(vec3 p, vec3 n, bool onTerrain) {
#if defined(HAS_AO)
  if (!ON_AO) return 1.0;
  float ao = onTerrain ? terrainAO(p) * treeAO(p) : 1.0;
#if defined(HAS_SDF)
  if (ON_SDF) ao *= sdfAO(p, n, 2.0);
#endif
  return ao;
#else
  return 1.0;
#endif
}
