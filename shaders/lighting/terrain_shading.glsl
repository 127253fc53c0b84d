// Terrain shading: albedo chosen by slope and height (grass, rock, snow), lit by the
// sun (Lambert, shadowed by a shadow ray through the same intersector) and by the sky.

vec3 terrainAlbedo(vec3 p, vec3 n) {
  float heightFrac = clamp((p.y - terrainMin.w) / max(terrainMax.w, 1e-6), 0.0, 1.0);
  float flatness = n.y;
  vec3 grass = vec3(0.10, 0.17, 0.04);
  vec3 dryGrass = vec3(0.24, 0.22, 0.09);
  vec3 rock = vec3(0.20, 0.16, 0.13);
  vec3 scree = vec3(0.30, 0.27, 0.23);
  vec3 snow = vec3(0.85, 0.88, 0.92);
  vec3 ground = mix(grass, dryGrass, smoothstep(0.2, 0.55, heightFrac));
  vec3 stone = mix(rock, scree, smoothstep(0.55, 0.8, flatness));
  vec3 c = mix(stone, ground, smoothstep(0.78, 0.9, flatness));
  float snowLine = 0.74 + 0.1 * (1.0 - flatness);
  float snowAmount = smoothstep(snowLine, snowLine + 0.08, heightFrac) * smoothstep(0.55, 0.75, flatness);
  return mix(c, snow, snowAmount);
}

float sunVisibility(vec3 p, vec3 n) {
#if defined(HAS_SHADOWS)
  // Start a little off the surface; the offset grows with distance from the eye, where
  // float positions are coarser.
  float bias = 0.02 + 2e-5 * length(p);
  TerrainHit s = marchTerrain(p + n * bias, sunDirection.xyz, kBig, march.z);
  return s.hit ? 0.0 : 1.0;
#else
  return 1.0;
#endif
}

vec3 shadeTerrain(vec3 p, vec3 n) {
  vec3 albedo = terrainAlbedo(p, n);
  float cosSun = max(dot(n, sunDirection.xyz), 0.0);
  vec3 direct = cosSun > 0.0 ? sunRadiance.rgb * (cosSun * sunVisibility(p, n) / kPi) : vec3(0.0);
  return albedo * (direct + skyIrradianceOverPi(n));
}
