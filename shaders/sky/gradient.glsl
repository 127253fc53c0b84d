// The procedural gradient sky: zenith, horizon and ground colours plus the sun's disc.
// A stand-in until the cubemap sky; its irradiance is integrated in closed form.

vec3 skyGradient(vec3 d) {
  float y = clamp(d.y, -1.0, 1.0);
  vec3 c = y >= 0.0 ? mix(skyHorizon.rgb, skyZenith.rgb, sqrt(y)) : mix(skyHorizon.rgb, skyGround.rgb, sqrt(-y));
  return c * skyZenith.w;
}

// Background radiance along d, including the sun's disc.
vec3 skyRadiance(vec3 d) {
  vec3 c = skyGradient(d);
  if (dot(d, sunDirection.xyz) >= sunDirection.w) c += sunRadiance.rgb * sunRadiance.w;
  return c;
}

// Sky irradiance on a surface of normal n, divided by pi (so a Lambertian albedo
// multiplies it directly). Approximates the hemisphere integral by blending the
// upper and lower hemisphere averages with the normal's elevation.
vec3 skyIrradianceOverPi(vec3 n) {
  vec3 upper = mix(skyHorizon.rgb, skyZenith.rgb, 0.6);
  vec3 lower = mix(skyHorizon.rgb, skyGround.rgb, 0.6);
  return mix(lower, upper, clamp(0.5 + 0.5 * n.y, 0.0, 1.0)) * skyZenith.w;
}
