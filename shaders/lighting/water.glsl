// Water (terrain.water_level): a horizontal plane over everything below it. At the
// surface, Schlick's Fresnel (F0 = 0.02, water's index 1.333) splits the light:
//  - the reflection goes on through the bounce loop, so terrain, objects and sky are
//    mirrored; the sun's glint is the GGX lobe of the mean wave normal, kept only where
//    the reflected ray reaches the sky (that ray is the glint's shadow ray);
//  - the transmitted part is the refracted ray to the bed, lit through the water and
//    attenuated by Beer-Lambert absorption along both paths, blended into the water
//    body's own scattered light (Premoze & Ashikhmin 2001, much simplified: one diffuse
//    reflectance for the body; the bed in the terrain's shadow, from the baked map, and
//    the clouds', not in the objects' or the trees'; no caustics).
// The waves are a sum of sine waves whose slopes fade where the pixel's footprint spans
// a quarter of their wavelength; the slope variance they lose widens the glint's lobe
// (Toksvig 2005), so the water neither aliases nor turns into a mirror far away.
// A camera under water sees every segment attenuated and in-scattered the same way.
// Scenes without water get the stubs at the end, which the compiler drops.

#if defined(HAS_WATER)
const float kWaterF0 = 0.02;
const float kWaterIor = 1.333;

// t (metres) at which the ray meets the water plane from above, or kBig.
float waterSurfaceT(vec3 ro, vec3 rd) {
  if (!ON_WATER || ro.y <= waterLevel.x || rd.y >= 0.0) return kBig;
  return (waterLevel.x - ro.y) / rd.y;
}

// Metres of the segment [0, t] that lie under water.
float underwaterLength(vec3 ro, vec3 rd, float t) {
  if (!ON_WATER) return 0.0;
  float y1 = ro.y + rd.y * t;
  bool startUnder = ro.y < waterLevel.x, endUnder = y1 < waterLevel.x;
  if (startUnder == endUnder) return startUnder ? t : 0.0;
  float tCross = (waterLevel.x - ro.y) / rd.y;
  return startUnder ? tCross : t - tCross;
}

// The light the water body scatters towards any viewer: its reflectance times the
// sun's and the sky's irradiance on the surface, over pi.
vec3 waterBodyRadiance() {
  vec3 irradiance = sunRadiance.rgb * max(sunDirection.y, 0.0) + kPi * skyIrradianceOverPi(vec3(0.0, 1.0, 0.0));
  return waterColour.rgb * irradiance / kPi;
}

// A segment's radiance seen through the water it crosses for length metres.
vec3 throughWater(vec3 radiance, float length) {
  if (!ON_WATER) return radiance;
  vec3 transmittance = exp(-waterLevel.yzw * length);
  return radiance * transmittance + waterBodyRadiance() * (1.0 - transmittance);
}

// The wave normal at camera-relative p: directional sine waves whose wave vectors are
// whole numbers of cycles over the material textures' period (materialFrame), so the
// pattern does not jump where the camera's offset wraps. unresolvedVariance: the slope
// variance of the waves faded out by the footprint.
vec3 waterNormal(vec3 p, Footprint f, out float unresolvedVariance) {
  // (direction x, direction z, wavelength in metres, slope amplitude)
  const vec4 kWaves[8] = vec4[](vec4(0.8, 0.6, 31.0, 0.035), vec4(-0.45, 0.89, 17.3, 0.035), vec4(0.96, -0.28, 9.1, 0.04),
                                vec4(-0.7, -0.71, 5.3, 0.04), vec4(0.2, 0.98, 2.9, 0.045), vec4(0.99, 0.1, 1.7, 0.045),
                                vec4(-0.86, 0.5, 0.97, 0.05), vec4(0.5, -0.87, 0.53, 0.05));
  float period = 256.0 / materialFrame.x;
  vec2 q = p.xz + materialFrame.yw;
  float footprint = max(length(f.dPdx.xz), length(f.dPdy.xz));
  vec2 slope = vec2(0.0);
  unresolvedVariance = 0.0;
  for (int i = 0; i < 8; ++i) {
    vec2 cycles = floor(kWaves[i].xy * (period / kWaves[i].z) + 0.5);
    vec2 k = 2.0 * kPi * cycles / period;
    float amplitude = kWaves[i].w * waterColour.w;
    float keep = 1.0 - smoothstep(0.25, 1.0, footprint / kWaves[i].z);
    slope += k / max(length(k), 1e-6) * (amplitude * keep * cos(dot(k, q) + float(i) * 1.7));
    unresolvedVariance += 0.5 * amplitude * amplitude * (1.0 - keep * keep);
  }
  return normalize(vec3(-slope.x, 1.0, -slope.y));
}

// What the refracted ray from the surface point p sees: the bed, lit through the water,
// or the water body where the bed is out of reach.
vec3 waterTransmitted(vec3 p, vec3 rd, vec3 n) {
  vec3 rt = refract(rd, n, 1.0 / kWaterIor);
  if (!(rt.y < 0.0)) rt = rd;  // a steep wave can send it up: take the flat surface's way
  TerrainHit bed = marchTerrain(p, rt, kBig, march.z, true);
  if (!bed.hit) return waterBodyRadiance();
  vec3 q = p + rt * bed.t;
  Footprint none = Footprint(vec3(0.0), vec3(0.0));
  vec3 nb = terrainShadingNormal(bed, none);
  float depth = max(waterLevel.x - q.y, 0.0);
  vec3 l = sunDirection.xyz;
  // The sun reaches the bed past the terrain's baked shadow map, where the scene has one
  // (a shadow ray per refracted ray would cost another march), through the clouds, and
  // past the crowns and the objects, by the visibility dry ground has (less its terrain
  // ray: the map stands in for that). Scenes without trees or objects compile that out.
  bool overMap;
  float sunLit = sunShadowedByMap(q + nb * (0.05 + 2e-5 * length(q)), overMap) ? 0.0 : cloudTransmittance(q, l);
  if (sunLit > 0.0) sunLit *= lightVisibility(q, nb, l, kBig, shadowParams.x, 0.05, false, false);
  vec3 irradiance = sunRadiance.rgb * (sunLit * max(dot(nb, l), 0.0)) * exp(-waterLevel.yzw * depth / max(l.y, 0.05)) +
                    kPi * skyIrradianceOverPi(nb) * exp(-waterLevel.yzw * depth);
  vec3 bedRadiance = terrainMaterial(q, nb, none).albedo / kPi * irradiance;
  return throughWater(bedRadiance, bed.t);
}

// The path meets the water surface at tWater. Returns kPathContinues (radiance took the
// transmitted light and the fog so far; the path goes on reflected; pendingGlint holds
// the sun's glint, relative to the new throughput, should the reflection reach the sky) or, at the last bounce,
// kPathSegment with the whole surface's radiance in segment.
int waterInteraction(float tWater, int iteration, vec3 rdDx, vec3 rdDy, inout vec3 ro, inout vec3 rd,
                     inout vec3 radiance, inout vec3 throughput, inout int bounce, out vec3 pendingGlint,
                     out vec3 segment, out float tSegment) {
  vec3 p = ro + rd * tWater;
  Footprint f = iteration == 0 ? hitFootprint(rd, tWater, vec3(0.0, 1.0, 0.0), rdDx, rdDy) : Footprint(vec3(0.0), vec3(0.0));
  float variance;
  vec3 n = waterNormal(p, f, variance);
  vec3 v = -rd;
  float fresnel = schlickFresnel(kWaterF0, dot(v, n));
  vec3 reflected = reflect(rd, n);
  reflected = normalize(vec3(reflected.x, max(abs(reflected.y), 1e-3), reflected.z));
  // GGX alpha of the unresolved slopes (alpha ~ sqrt(2) x their RMS), as perceptual roughness.
  float roughness = sqrt(clamp(0.01 + sqrt(2.0 * variance), 0.01, 1.0));
  vec3 glint = ggxSpecular(n, v, sunDirection.xyz, vec3(kWaterF0), roughness) * sunRadiance.rgb;
  vec3 transmitted = (1.0 - fresnel) * waterTransmitted(p, rd, n);
  pendingGlint = vec3(0.0);
  tSegment = tWater;
  if (bounce >= march.w) {
    segment = transmitted + fresnel * skyRadiance(reflected) + glint;
    return kPathSegment;
  }
  Media media = mediaAlong(ro, rd, tWater, true);
  radiance += throughput * (transmitted * media.transmittance + media.inscattered);
  // Relative to the reflected path's throughput, which the glint's own Fresnel is not.
  pendingGlint = glint / fresnel;
  throughput *= media.transmittance * fresnel;
  ro = p + vec3(0.0, 1e-3 + 2e-6 * length(p), 0.0);
  rd = reflected;
  ++bounce;
  segment = vec3(0.0);
  return kPathContinues;
}
#else
float waterSurfaceT(vec3 ro, vec3 rd) { return kBig; }
vec3 throughWater(vec3 radiance, float length) { return radiance; }
float underwaterLength(vec3 ro, vec3 rd, float t) { return 0.0; }
int waterInteraction(float tWater, int iteration, vec3 rdDx, vec3 rdDy, inout vec3 ro, inout vec3 rd,
                     inout vec3 radiance, inout vec3 throughput, inout int bounce, out vec3 pendingGlint,
                     out vec3 segment, out float tSegment) {
  pendingGlint = vec3(0.0);
  segment = vec3(0.0);
  tSegment = kBig;
  return kPathSegment;
}
#endif
