// Point and spot lights. Radiant intensity falls off as 1/d^2, windowed to reach zero
// at each light's range (Karis 2013, "Real shading in Unreal Engine 4"), so that a
// light costs nothing beyond it; a spot fades smoothly between its inner and outer
// angles. Visibility is the sun's (lighting/shadows.glsl): a hard shadow through the
// terrain intersector and the objects' soft shadow, whose penumbra follows the
// emitter's radius. Shadow rays end at the emitter's surface, so that a light inside an
// emissive object no larger than its radius still lights its surroundings.

layout(std140, binding = 3) uniform Lights {
  ivec4 lightCount;                 // x = number of lights
  vec4 lightPositionRange[8];       // camera-relative position (metres); w = range (metres)
  vec4 lightIntensity[8];           // rgb = colour x intensity; w = emitter radius (metres)
  vec4 lightSpotDirection[8];       // unit axis
  vec4 lightSpotScaleOffset[8];     // x, y: cone fall-off = clamp(cos * x + y, 0, 1)^2
};

// Light i as seen from p: its unit direction l, distance and the radiance it brings
// (before the cosine). False when p is beyond its range or outside its cone.
struct LightSample {
  vec3 l;
  float distance;  // metres
  vec3 radiance;
};

bool sampleLight(int i, vec3 p, out LightSample s) {
  vec3 toLight = lightPositionRange[i].xyz - p;
  float d2 = max(dot(toLight, toLight), 1e-8);
  float x2 = d2 / (lightPositionRange[i].w * lightPositionRange[i].w);
  if (x2 >= 1.0) return false;
  s.distance = sqrt(d2);
  s.l = toLight / s.distance;
  float window = (1.0 - x2 * x2) * (1.0 - x2 * x2);
  float cone = clamp(dot(-s.l, lightSpotDirection[i].xyz) * lightSpotScaleOffset[i].x + lightSpotScaleOffset[i].y, 0.0, 1.0);
  if (cone <= 0.0) return false;
  s.radiance = lightIntensity[i].rgb * (window * cone * cone / max(d2, 1e-4));
  return true;
}

// 0 = shadowed, 1 = lit, between them the objects' penumbra.
float lightVisibility(int i, vec3 p, vec3 n, LightSample s) {
  vec3 o = p + n * (0.01 + 2e-5 * length(p));
  // Stop a radius short of the emitter's surface: the penumbra estimate would darken
  // towards an emissive shell around the light.
  float reach = max(s.distance - 2.0 * lightIntensity[i].w, 0.0);
  if (marchTerrain(o, s.l, reach, march.z).hit) return 0.0;
#if defined(HAS_SDF)
  // The penumbra's sharpness: the light's angular radius seen from p is radius / d.
  float k = clamp(s.distance / max(lightIntensity[i].w, 1e-3), 2.0, 64.0);
  return sdfSoftShadow(o, s.l, k, reach);
#else
  return 1.0;
#endif
}

// Reflected radiance from every light at p: a Lambertian part of albedo diffuse and a
// GGX part of reflectance f0.
vec3 shadeLights(vec3 p, vec3 n, vec3 v, vec3 diffuse, vec3 f0, float rough) {
  vec3 sum = vec3(0.0);
  for (int i = 0; i < lightCount.x; ++i) {
    LightSample s;
    if (!sampleLight(i, p, s)) continue;
    float nl = dot(n, s.l);
    if (nl <= 0.0) continue;
    float vis = lightVisibility(i, p, n, s);
    if (vis <= 0.0) continue;
    sum += (diffuse * (nl / kPi) + ggxSpecular(n, v, s.l, f0, rough)) * s.radiance * vis;
  }
  return sum;
}
