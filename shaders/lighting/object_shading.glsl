// SDF objects' materials as Surfaces (lighting/surface.glsl): diffuse is a dielectric
// (F0 = 0.04) of the material's albedo and roughness, optionally textured with one of the
// terrain's material textures, biplanar in the object's own frame (so the texture stays
// on the object as it turns) and filtered by the ray's footprint; metal reflects only,
// with its albedo as F0. Emissive, mirror and glass materials are handled by the path
// itself (render/terrain.frag).

// p, n: camera-relative hit and normal; group: the hit group, whose first object's frame
// maps the texture; f: the pixel's footprint (zero for secondary rays: finest level).
Surface objectSurface(vec3 p, vec3 n, int material, int group, Footprint f) {
  vec4 am = materialAlbedo[material];
  bool metal = materialIds[material].x == kMaterialMetal;
  vec3 albedo = metal ? vec3(0.0) : am.rgb;
#if defined(HAS_MATERIAL_TEXTURES)
  int texture = materialIds[material].y;
  if (ON_MATERIAL_TEXTURES && !metal && texture != kTextureNone) {
    SdfObject o = objects[groupRange[group].x];
    mat3 localFromWorld = transpose(mat3(o.rot0.xyz, o.rot1.xyz, o.rot2.xyz));
    float perMetre = materialTexture[material].x;
    Footprint local = Footprint(localFromWorld * f.dPdx, localFromWorld * f.dPdy);
    Biplanar b = biplanarMapping(localFromWorld * (p - o.positionScale.xyz) * perMetre, localFromWorld * n, local,
                                 perMetre);
    vec3 t = texture == kTextureRock    ? biplanar(uRockTexture, b) / kRockMean
             : texture == kTextureGrass ? biplanar(uGrassTexture, b) / kGrassMean
                                        : biplanar(uSnowTexture, b) / kSnowMean;
    albedo *= t;
  }
#endif
  return Surface(p, n, albedo, metal ? am.rgb : vec3(0.04), max(am.w, 0.02), false);
}
