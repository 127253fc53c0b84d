// The media between the eye and a surface: the scene's height fog and the aerial
// perspective of the clear-sky atmosphere (sky/atmosphere.h), both exponential in height
// and integrated in closed form along the ray. Density sigma(y) = a * exp(-b * (y -
// yStart)) with a the density at the segment's start; optical depth to distance t along
// unit rd:
//   tau = a * (1 - exp(-k t)) / k,  k = b * rd.y,  and a * t as k -> 0.
// It is evaluated in logarithms: with a falloff of a few metres, a underflows to 0 over a
// few hundred metres of height while the other factor overflows to infinity, and 0 * inf
// is NaN.
//  - Fog (HAS_FOG): a = fogParams.x (log, at the camera's height), b = fogParams.y; its
//    light is the fog colour plus a forward glow around the sun.
//  - Aerial perspective (HAS_AERIAL_PERSPECTIVE): Rayleigh (spectral) and Mie, each with
//    its own scale height. Its light is the single-scattering limit (1 - T) L_inf per
//    channel, where L_inf, the radiance of an endless path in that direction, is the
//    sky's own (blurred, and at the horizon for rays below it): in a homogeneous layer
//    that limit is exact, and it keeps the haze the colour of whatever sky is loaded,
//    image skies and sunsets included.

// Optical depth of unit rd over [0, t] from ro in a medium of density exp(logA - b * y),
// y camera-relative.
float exponentialOpticalDepth(float logAtEye, float b, vec3 ro, vec3 rd, float t) {
  float logA = logAtEye - b * ro.y;
  float k = b * rd.y;
  float x = -k * t;
  float logQ;  // log of (1 - exp(x)) / k, which is positive for any sign of k
  if (abs(x) < 1e-4) logQ = log(t) + log(1.0 + 0.5 * x);
  else if (x > 20.0) logQ = x - log(-k);  // 1 - exp(x) ~ -exp(x), and k < 0
  else logQ = log((1.0 - exp(x)) / k);
  return exp(min(logA + logQ, 80.0));
}

float fogOpticalDepth(vec3 ro, vec3 rd, float t) { return exponentialOpticalDepth(fogParams.x, fogParams.y, ro, rd, t); }

#if defined(HAS_AERIAL_PERSPECTIVE)
vec3 airTransmittance(vec3 ro, vec3 rd, float t) {
  float rayleigh = exponentialOpticalDepth(airHeights.x, airHeights.y, ro, rd, t);
  float mie = exponentialOpticalDepth(airHeights.z, airHeights.w, ro, rd, t);
  return exp(-(airScattering.rgb * rayleigh + airScattering.w * mie));
}
#endif

// What the media do to a segment of t metres: what they leave of its radiance, per
// channel, and the light they scatter towards the eye over it, each medium evaluated
// once. withAir: false for the sky, whose radiance has its atmosphere in it already.
struct Media {
  vec3 transmittance;
  vec3 inscattered;
};

Media mediaAlong(vec3 ro, vec3 rd, float t, bool withAir) {
  Media m = Media(vec3(1.0), vec3(0.0));
#if defined(HAS_FOG)
  if (ON_FOG) {
    float fog = exp(-fogOpticalDepth(ro, rd, t));
    float sunAmount = pow(max(dot(rd, sunDirection.xyz), 0.0), 8.0);
    m.transmittance = vec3(fog);
    m.inscattered = (fogColour.rgb + sunRadiance.rgb * (0.08 * sunAmount)) * (1.0 - fog);
  }
#endif
#if defined(HAS_AERIAL_PERSPECTIVE)
  if (withAir && ON_AERIAL_PERSPECTIVE) {
    vec3 air = airTransmittance(ro, rd, t);
    m.transmittance *= air;
    m.inscattered += (1.0 - air) * skySpecular(normalize(vec3(rd.x, max(rd.y, 0.03), rd.z)), 0.5);
  }
#endif
  return m;
}
