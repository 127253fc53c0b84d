// Height-exponential fog, integrated in closed form along the ray: density
// sigma(y) = a * exp(-b * (y - yCamera)), with a = fogParams.x (1/m) at the camera's height
// and b = fogParams.y (1/m). Optical depth from the eye to distance t along unit rd:
//   tau = a * (1 - exp(-b * rd.y * t)) / (b * rd.y),  and a * t as rd.y -> 0.

float fogOpticalDepth(vec3 rd, float t) {
  float a = fogParams.x, b = fogParams.y;
  float k = b * rd.y;
  if (abs(k * t) < 1e-4) return a * t * (1.0 - 0.5 * k * t);
  return a * (1.0 - exp(-k * t)) / k;
}

vec3 applyFog(vec3 radiance, vec3 rd, float t) {
  float transmittance = exp(-fogOpticalDepth(rd, t));
  float sunAmount = pow(max(dot(rd, sunDirection.xyz), 0.0), 8.0);
  vec3 inscatter = fogColour.rgb + sunRadiance.rgb * (0.08 * sunAmount);
  return radiance * transmittance + inscatter * (1.0 - transmittance);
}
