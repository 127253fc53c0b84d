// Height-exponential fog, integrated in closed form along the ray: density
// sigma(y) = a * exp(-b * (y - yCamera)), with a = fogParams.x (1/m) at the camera's height
// and b = fogParams.y (1/m). Optical depth from the eye to distance t along unit rd:
//   tau = a * (1 - exp(-b * rd.y * t)) / (b * rd.y),  and a * t as rd.y -> 0.

// ro is the segment's start (camera-relative): the density there is a * exp(-b * ro.y).
float fogOpticalDepth(vec3 ro, vec3 rd, float t) {
  float a = fogParams.x * exp(-fogParams.y * ro.y), b = fogParams.y;
  float k = b * rd.y;
  if (abs(k * t) < 1e-4) return a * t * (1.0 - 0.5 * k * t);
  return a * (1.0 - exp(-k * t)) / k;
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
