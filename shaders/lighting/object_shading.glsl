// SDF objects' materials as Surfaces (lighting/surface.glsl): diffuse is a dielectric
// (F0 = 0.04) of the material's albedo and roughness, metal reflects only, with its albedo
// as F0. Emissive, mirror and glass materials are handled by the path itself
// (render/terrain.frag).

Surface objectSurface(vec3 p, vec3 n, int material) {
  vec4 am = materialAlbedo[material];
  bool metal = int(materialEmission[material].w + 0.5) == 1;
  return Surface(p, n, metal ? vec3(0.0) : am.rgb, metal ? am.rgb : vec3(0.04), max(am.w, 0.02), false);
}
