// The vegetation's looks (terrain/trees.glsl traces it): a crown as a Surface, and the
// colour a forest averages to beyond the distance its trees are traced to.
#if defined(HAS_SCATTER)
// A tree as a Surface (lighting/surface.glsl). A crown: the ellipsoid's normal, roughened
// by clumps of foliage (a few octaves of waves in world space), darker towards the
// crown's underside, which sees less of the sky. A trunk: bark.
Surface treeSurface(TreeHit tree, vec3 ro, vec3 rd) {
  vec3 p = ro + rd * tree.t;
  int kind = int(scatterGround[tree.layer].w);
  // The trunk, where the crown is met later or not at all: bark, its normal the
  // cylinder's, ridged along its length.
  float crownT = crownEntry(kind, ro, rd, tree.centre, tree.radii);
  if (crownT < 0.0 || crownT > tree.t) {
    vec3 world = p + materialFrame.yzw;
    vec2 radial = normalize(p.xz - tree.centre.xz + vec2(1e-6, 0.0));
    float around = atan(radial.y, radial.x);
    vec3 tangent = vec3(-radial.y, 0.0, radial.x);
    vec3 barkNormal = normalize(vec3(radial.x, 0.0, radial.y) + 0.25 * sin(around * 9.0 + sin(world.y * 1.7)) * tangent);
    return Surface(p, barkNormal, vec3(0.07, 0.055, 0.04), vec3(0.03), 0.9, false);
  }
  vec3 n;
  float up;  // 0 at the crown's underside, 1 at its top
  if (kind == 0) {  // a cone: (x, k^2 (apex - y), z), or its base
    vec3 q = p - tree.centre;
    float k2 = (tree.radii.x / tree.radii.y) * (tree.radii.x / tree.radii.y);
    n = q.y < 1e-3 * tree.radii.y ? vec3(0.0, -1.0, 0.0) : normalize(vec3(q.x, k2 * (tree.radii.y - q.y), q.z));
    up = clamp(q.y / tree.radii.y, 0.0, 1.0);
  } else {
    n = normalize((p - tree.centre) / (tree.radii * tree.radii));
    up = clamp(0.5 + 0.5 * (p.y - tree.centre.y) / tree.radii.y, 0.0, 1.0);
  }
  vec3 world = p + materialFrame.yzw;
  vec3 bump = sin(world * 4.3 + sin(world.zxy * 2.1) * 2.0) + 0.6 * sin(world.yzx * 9.7 + world.zxy * 3.1);
  n = normalize(n + 0.3 * bump);
  float tone = 0.8 + 0.4 * pcgHash(uint(int(floor(tree.centre.x + materialFrame.y))), uint(int(floor(tree.centre.z + materialFrame.w))), 7u);
  vec3 albedo = scatterLook[tree.layer].rgb * tone * mix(0.45, 1.0, up);
  return Surface(p, n, albedo, vec3(0.03), 0.85, false);
}

// The ground where a layer grows: a floor of litter and undergrowth between the trees,
// and beyond terrain.scatter_distance the colour the trees average to (the crowns' share
// of the ground, their foliage half in shade), so that a forest does not end at a line.
// slope: the ground's, metres per metre.
vec3 forestTint(vec3 p, float slope, vec3 albedo) {
  if (!ON_SCATTER) return albedo;
  float far = smoothstep(0.8, 1.0, length(p) / max(scatterView.x, 1e-3));
  for (int L = 0; L < scatterCount.x; ++L) {
    vec4 shape = scatterShape[L];
    vec4 rule = scatterGround[L];
    float grows = p.y < waterLevel.x ? 0.0 : shape.y * scatterSuitability(slope, p.y, rule.x, rule.y, rule.z);
    albedo = mix(albedo, vec3(0.05, 0.065, 0.025), 0.8 * grows);
    float crownShare = min(1.0, 3.14159 * 0.25 * shape.w * shape.w / (shape.x * shape.x));
    albedo = mix(albedo, scatterLook[L].rgb * 0.6, far * crownShare * grows);
  }
  return albedo;
}
#else
Surface treeSurface(TreeHit tree, vec3 ro, vec3 rd) {
  return Surface(vec3(0.0), vec3(0.0, 1.0, 0.0), vec3(0.0), vec3(0.0), 1.0, false);
}
vec3 forestTint(vec3 p, float slope, vec3 albedo) { return albedo; }
#endif
