// Sun visibility, shared by the terrain and the objects: the terrain's hard shadow
// through the same intersector as the primary rays, then the objects' soft shadow.
// The shadow ray starts off the surface by minBias metres plus an offset that grows with
// distance from the eye, where float positions are coarser.
float sunVisibility(vec3 p, vec3 n, float minBias) {
  vec3 o = p + n * (minBias + 2e-5 * length(p));
#if defined(HAS_SHADOWS)
  if (marchTerrain(o, sunDirection.xyz, kBig, march.z).hit) return 0.0;
#endif
#if defined(HAS_SDF)
  return sdfSoftShadow(o, sunDirection.xyz, 12.0, kBig);
#else
  return 1.0;
#endif
}
