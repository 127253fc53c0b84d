// Microfacet specular: GGX distribution (Walter et al. 2007) with the Schlick-GGX
// Smith masking (k = alpha / 2) and Schlick's Fresnel; shared by the objects' metals
// and every light's specular lobe.

// Schlick's Fresnel for a dielectric of reflectance f0 at normal incidence, at cosTheta
// between the direction and the normal (clamped to [0, 1]): the GGX lobe below, glass
// and water.
float schlickFresnel(float f0, float cosTheta) {
  return f0 + (1.0 - f0) * pow(1.0 - clamp(cosTheta, 0.0, 1.0), 5.0);
}

float ggxD(float nh, float a) {
  float a2 = a * a, d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}

float smithG1(float nx, float a) {
  float k = a * 0.5;
  return nx / (nx * (1.0 - k) + k);
}

// BRDF times cos(n, l) for unit n, v (towards the eye) and l (towards the light); rough
// is perceptual roughness.
vec3 ggxSpecular(vec3 n, vec3 v, vec3 l, vec3 f0, float rough) {
  float nl = max(dot(n, l), 0.0);
  if (nl <= 0.0) return vec3(0.0);
  float nv = clamp(dot(n, v), 1e-4, 1.0);
  vec3 h = normalize(v + l);
  float a = rough * rough;
  vec3 fresnel = f0 + (1.0 - f0) * pow(1.0 - max(dot(v, h), 0.0), 5.0);
  return fresnel * (ggxD(max(dot(n, h), 0.0), a) * smithG1(nv, a) * smithG1(nl, a) / (4.0 * nv));
}
