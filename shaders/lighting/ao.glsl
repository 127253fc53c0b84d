// Ambient occlusion of the sky light.
//  terrainAO: horizon-based (after Bavoil & Sainz's HBAO, on the heightfield rather than
//    a depth buffer): the mean, over 6 directions, of the sine of the highest terrain
//    elevation seen within 3 and 12 cells.
//  sdfAO: 5 samples of the objects' distance along the normal (Quilez), each sample's
//    shortfall h - d weighted and normalised by h, so that it does not depend on scale.

float terrainAO(vec3 p, vec3 n) {
  float cell = min(terrainGrid.z, terrainGrid.w);
  float occlusion = 0.0;
  for (int i = 0; i < 6; ++i) {
    float a = float(i) * (kPi / 3.0) + 0.3;
    vec2 dir = vec2(cos(a), sin(a));
    float horizon = 0.0;
    for (int j = 0; j < 2; ++j) {
      float r = cell * (j == 0 ? 3.0 : 12.0);
      vec2 q = p.xz + dir * r;
      float rise = terrainHeightAt(q) - p.y;
      horizon = max(horizon, rise / sqrt(rise * rise + r * r));
    }
    occlusion += horizon;
  }
  // A surface facing the horizon sees half the sky however open the land is: weight by
  // how much the normal faces up.
  return clamp(1.0 - occlusion / 6.0, 0.0, 1.0);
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
  float ao = onTerrain ? terrainAO(p, n) : 1.0;
#if defined(HAS_SDF)
  ao *= sdfAO(p, n, 2.0);
#endif
  return ao;
#else
  return 1.0;
#endif
}
