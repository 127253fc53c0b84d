// Shading of SDF objects: diffuse (Lambert), metal (GGX: the sky's prefiltered chain and
// DFG for the environment, the analytic lobe for the sun) and emissive materials, lit
// by the sun (lighting/shadows.glsl) and the sky.

float ggxD(float nh, float a) {
  float a2 = a * a, d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}

float smithG1(float nx, float a) {
  float k = a * 0.5;
  return nx / (nx * (1.0 - k) + k);
}

vec3 shadeObject(vec3 p, vec3 n, vec3 v, int material) {
  vec4 am = materialAlbedo[material];
  vec4 em = materialEmission[material];
  int type = int(em.w + 0.5);
  if (type == 2) return em.rgb;
  float cosSun = max(dot(n, sunDirection.xyz), 0.0);
  float vis = cosSun > 0.0 ? sunVisibility(p, n, 0.01) : 0.0;
  float nv = clamp(dot(n, v), 1e-4, 1.0);
  if (type == 1) {
    float rough = max(am.w, 0.02);
    vec2 dfg = skyDfg(nv, rough);
    vec3 f0 = am.rgb;
    vec3 env = skySpecular(reflect(-v, n), rough) * (f0 * dfg.x + dfg.y) * ambientOcclusion(p, n, false);
    vec3 h = normalize(v + sunDirection.xyz);
    float a = rough * rough;
    vec3 fresnel = f0 + (1.0 - f0) * pow(1.0 - max(dot(v, h), 0.0), 5.0);
    vec3 sun = fresnel * (ggxD(max(dot(n, h), 0.0), a) * smithG1(nv, a) * smithG1(cosSun, a) / (4.0 * nv)) *
               sunRadiance.rgb * vis;
    return env + (cosSun > 0.0 ? sun : vec3(0.0));
  }
  return am.rgb * (sunRadiance.rgb * (cosSun * vis / kPi) + skyIrradianceOverPi(n) * ambientOcclusion(p, n, false));
}
