// Height-exponential fog, integrated in closed form along the ray: density
// sigma(y) = a * exp(-b * (y - yCamera)), with log(a) = fogParams.x (a in 1/m, at the
// camera's height) and b = fogParams.y (1/m). Optical depth from the segment's start to
// distance t along unit rd:
//   tau = a0 * (1 - exp(-k t)) / k,  k = b * rd.y,  and a0 * t as k -> 0,
// with a0 the density at the start. It is evaluated in logarithms: with a falloff of a
// few metres, a0 underflows to 0 over a few hundred metres of height while the other
// factor overflows to infinity, and 0 * inf is NaN.
float fogOpticalDepth(vec3 ro, vec3 rd, float t) {
  float b = fogParams.y;
  float logA = fogParams.x - b * ro.y;
  float k = b * rd.y;
  float x = -k * t;
  float logQ;  // log of (1 - exp(x)) / k, which is positive for any sign of k
  if (abs(x) < 1e-4) logQ = log(t) + log(1.0 + 0.5 * x);
  else if (x > 20.0) logQ = x - log(-k);  // 1 - exp(x) ~ -exp(x), and k < 0
  else logQ = log((1.0 - exp(x)) / k);
  return exp(min(logA + logQ, 80.0));
}

float fogTransmittance(vec3 ro, vec3 rd, float t) {
#if defined(HAS_FOG)
  return exp(-fogOpticalDepth(ro, rd, t));
#else
  return 1.0;
#endif
}

// Light scattered towards the eye along the segment: the fog colour plus the sun's
// forward-scattering glow.
vec3 fogInscattered(vec3 ro, vec3 rd, float t) {
#if defined(HAS_FOG)
  float sunAmount = pow(max(dot(rd, sunDirection.xyz), 0.0), 8.0);
  vec3 inscatter = fogColour.rgb + sunRadiance.rgb * (0.08 * sunAmount);
  return inscatter * (1.0 - fogTransmittance(ro, rd, t));
#else
  return vec3(0.0);
#endif
}
