// The terrain's material: a rough dielectric (F0 = 0.04) whose albedo and roughness are
// chosen by the terrain's shape, as terrain tools do: slope and height (grass, rock,
// scree, snow), and the baked masks of terrain/masks.h (curvature: scree at the feet of
// cliffs, snow in hollows; D8 flow: wet valleys and gullies), rock strata on cliffs,
// patches of colour in rock and ground and streaks down steep rock, and
// snow on ground shaded from the sun, above a wavering snow line; the strengths are the
// scene's (terrain.materials). Textured biplanar (HAS_MATERIAL_TEXTURES), optionally
// under a colour map, with micro-relief in its normal (HAS_DETAIL); lit by
// lighting/surface.glsl like every other surface.

struct TerrainMaterial {
  vec3 albedo;
  float roughness;  // perceptual, [0, 1]
  // The albedo without the detail of the material textures and the colour map, which
  // are filtered by footprint: what edge-adaptive antialiasing judges (terrain.frag).
  vec3 plainAlbedo;
};

// The screen-space footprint of a hit, for texture filtering in non-uniform control flow
// (where implicit derivatives are undefined): ray differentials (Igehy 1999) transferred
// to the surface plane give dP/dx and dP/dy.
struct Footprint {
  vec3 dPdx, dPdy;
};

Footprint hitFootprint(vec3 rd, float t, vec3 n, vec3 rdDx, vec3 rdDy) {
  float dn = dot(rd, n);
  dn = abs(dn) < 1e-4 ? (dn < 0.0 ? -1e-4 : 1e-4) : dn;
  Footprint f;
  f.dPdx = t * rdDx - (t * dot(rdDx, n) / dn) * rd;
  f.dPdy = t * rdDy - (t * dot(rdDy, n) / dn) * rd;
  return f;
}

// The exact patch's normal, or the wall's or apron's.
vec3 terrainGeometricNormal(TerrainHit hit) {
  return hit.part == kTerrainSurface ? terrainNormal(hit.cell, hit.uv) : hit.faceNormal;
}

// A terrain hit's footprint, on its tangent plane.
Footprint terrainFootprint(TerrainHit hit, vec3 rd, vec3 rdDx, vec3 rdDy) {
  return hitFootprint(rd, hit.t, terrainGeometricNormal(hit), rdDx, rdDy);
}

// The smooth shading normal (terrain/heightfield.glsl) filtered by the footprint f; the
// walls and the apron are flat.
vec3 terrainShadingNormal(TerrainHit hit, Footprint f) {
  if (hit.part != kTerrainSurface) return hit.faceNormal;
  return terrainShadingNormal(hit.cell, hit.uv, f.dPdx.xz / terrainGrid.zw, f.dPdy.xz / terrainGrid.zw);
}

#if defined(HAS_DETAIL)
// Micro-relief below the heightmap's resolution (terrain.materials.detail): bump mapping
// (Blinn 1978) by a solid value noise with analytic derivatives (Quilez, "Value noise
// derivatives", 2008), four octaves a third of each other, from the map's cell size
// down. Each octave fades out where it is finer than about two pixels' footprint, so
// nothing aliases; the intersection and the materials keep the smooth surface.

// Value noise in [0, 1] at x (lattice units) and its gradient, repeating every `period`
// lattice cells (a whole number), so that it wraps with the world frame (common/ids.glsl).
vec4 valueNoiseGrad(vec3 x, float period) {
  vec3 i = floor(x), f = x - i;
  vec3 u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
  vec3 du = 30.0 * f * f * (f * (f - 2.0) + 1.0);
  uvec3 lo = uvec3(mod(i, period)), hi = uvec3(mod(i + 1.0, period));
  float a = pcgHash(lo.x, lo.y, lo.z), b = pcgHash(hi.x, lo.y, lo.z);
  float cc = pcgHash(lo.x, hi.y, lo.z), d = pcgHash(hi.x, hi.y, lo.z);
  float e = pcgHash(lo.x, lo.y, hi.z), g = pcgHash(hi.x, lo.y, hi.z);
  float h = pcgHash(lo.x, hi.y, hi.z), k = pcgHash(hi.x, hi.y, hi.z);
  float k1 = b - a, k2 = cc - a, k3 = e - a, k4 = a - b - cc + d, k5 = a - cc - e + h, k6 = a - b - e + g;
  float k7 = -a + b + cc - d + e - g - h + k;
  float value = a + k1 * u.x + k2 * u.y + k3 * u.z + k4 * u.x * u.y + k5 * u.y * u.z + k6 * u.z * u.x +
                k7 * u.x * u.y * u.z;
  vec3 grad = du * vec3(k1 + k4 * u.y + k6 * u.z + k7 * u.y * u.z, k2 + k5 * u.z + k4 * u.x + k7 * u.z * u.x,
                        k3 + k6 * u.x + k5 * u.y + k7 * u.x * u.y);
  return vec4(value, grad);
}

// The shading normal n bumped by the micro-relief at p (camera-relative), for a pixel
// whose footprint on the surface is f.
vec3 terrainDetailNormal(vec3 p, vec3 n, Footprint f) {
  if (!ON_DETAIL) return n;
  float footprint = max(length(f.dPdx), length(f.dPdy));  // metres
  // Lattice cells per world-frame period for the first octave: about one per map cell.
  float period = float(kMaterialFrameTiles) / materialFrame.x;
  float cells = clamp(round(period / min(terrainGrid.z, terrainGrid.w)), 1.0, 1e5);
  vec3 world = vec3(p.x + materialFrame.y, p.y + materialFrame.z, p.z + materialFrame.w);
  vec3 slope = vec3(0.0);
  float amplitude = 1.0;
  for (int octave = 0; octave < 4; ++octave) {
    float perMetre = cells / period;
    float fade = 1.0 - smoothstep(0.25, 0.5, footprint * perMetre);
    if (fade <= 0.0) break;
    // The noise's height is amplitude / perMetre metres, so its slope is amplitude.
    slope += (fade * amplitude) * valueNoiseGrad(world * perMetre, cells).yzw;
    cells *= 3.0;
    amplitude *= 0.7;
  }
  slope *= terrainLayers.y;
  // Faded out entirely (a distant pixel), the normal is left exactly as it was.
  return dot(slope, slope) > 0.0 ? normalize(n - (slope - dot(slope, n) * n)) : n;
}
#else
vec3 terrainDetailNormal(vec3 p, vec3 n, Footprint f) { return n; }
#endif

#if defined(HAS_COLOUR_MAP)
// terrain.colour_map: sRGB, mipmapped, one texel per cell.
layout(binding = kUnitColourMap) uniform sampler2D uColourMap;
#endif

#if defined(HAS_MATERIAL_TEXTURES)
// sRGB albedo textures with mipmaps: trilinear, anisotropic up to render.anisotropy (1 by
// default: on llvmpipe any more costs about 25x), repeating.
layout(binding = kUnitRock) uniform sampler2D uRockTexture;
layout(binding = kUnitRock + 1) uniform sampler2D uGrassTexture;
layout(binding = kUnitRock + 2) uniform sampler2D uSnowTexture;

// The textures' mean albedos: dividing them out leaves the detail, and the palette or
// a material sets the level.
const vec3 kRockMean = vec3(0.24, 0.20, 0.17);
const vec3 kGrassMean = vec3(0.11, 0.17, 0.04);
const vec3 kSnowMean = vec3(0.84, 0.88, 0.92);

// Biplanar mapping (Quilez, "Biplanar mapping", 2020): of the three axis projections of
// triplanar mapping, only the two along the normal's largest and middle components, each
// weighted by how far its component exceeds 1/sqrt(3). A projection's weight is 0 where
// its axis is about to stop being one of the two (the middle component equals the
// smallest there, and both are at most 1/sqrt(3)), so the blend has no seam; the
// largest component is at least 1/sqrt(3), so one projection is always read. Two reads
// a texture where triplanar took three, each a trilinear lookup with its own analytic
// gradients, the dearest part of the material on llvmpipe. Ground sloping less than about
// 35 degrees (middle component below 1/sqrt(3)) takes one where the hardware branches
// on it; llvmpipe, whose eight lanes seldom agree on it, reads both.
// Axis x projects to (z, y), y to (x, z), z to (x, y).
struct Biplanar {
  vec2 uv0, dx0, dy0;  // the major projection: texture coordinates and footprint, in tiles
  vec2 uv1, dx1, dy1;  // the middle one
  float w1;            // the middle one's weight, of 1 (the major's is 1 - w1)
};

vec2 projectAxis(vec3 v, int axis) { return axis == 0 ? v.zy : (axis == 1 ? v.xz : v.xy); }

// q: the point in tiles; n: the unit normal in the same frame; f: the footprint in
// metres, which s converts to tiles.
Biplanar biplanarMapping(vec3 q, vec3 n, Footprint f, float s) {
  vec3 a = abs(n);
  int major = a.x > a.y && a.x > a.z ? 0 : (a.y > a.z ? 1 : 2);
  int minor = a.x < a.y && a.x <= a.z ? 0 : (a.y <= a.z ? 1 : 2);
  int middle = 3 - major - minor;
  float aMajor = major == 0 ? a.x : (major == 1 ? a.y : a.z);
  float aMiddle = middle == 0 ? a.x : (middle == 1 ? a.y : a.z);
  // (|n_i| - 1/sqrt(3)) / (1 - 1/sqrt(3)), to the 4th power: about as sharp a blend as
  // triplanar's |n|^4. The major's is kept above 0 for the normal along (1, 1, 1), where
  // all three are 1/sqrt(3).
  vec2 w = clamp((vec2(aMajor, aMiddle) - 0.57735027) * 2.3660254, 0.0, 1.0);
  w *= w;
  w *= w;
  w.x = max(w.x, 1e-6);
  Biplanar b;
  b.uv0 = projectAxis(q, major);
  b.dx0 = projectAxis(f.dPdx, major) * s;
  b.dy0 = projectAxis(f.dPdy, major) * s;
  b.uv1 = projectAxis(q, middle);
  b.dx1 = projectAxis(f.dPdx, middle) * s;
  b.dy1 = projectAxis(f.dPdy, middle) * s;
  b.w1 = w.y / (w.x + w.y);
  return b;
}

// The middle projection is not read where its weight is 0 (for all the lanes at once,
// on SIMD hardware).
vec3 biplanar(sampler2D tex, Biplanar b) {
  vec3 c = textureGrad(tex, b.uv0, b.dx0, b.dy0).rgb;
  if (b.w1 > 0.0) c = mix(c, textureGrad(tex, b.uv1, b.dx1, b.dy1).rgb, b.w1);
  return c;
}
#endif

// The spatial frequency (radians per metre) nearest radPerMetre that repeats a whole
// number of times over the world frame's period (common/ids.glsl), so that a pattern
// laid out in world x, z has no seam where they wrap.
float wrapped(float radPerMetre) {
  float period = float(kMaterialFrameTiles) / materialFrame.x;
  return max(1.0, round(radPerMetre * period / (2.0 * kPi))) * 2.0 * kPi / period;
}

// A hash of a lattice point to [0, 1): two multiplies, where pcgHash takes seven (the
// variation below reads sixteen a pixel; its patterns need no more).
float latticeHash(uint x, uint y, uint seed) {
  uint h = (x * 1597334677u) ^ (y * 3812015801u) ^ seed;
  h = (h ^ (h >> 16u)) * 2246822519u;
  h ^= h >> 13u;
  return float(h >> 8u) * (1.0 / 16777216.0);
}

// Value noise in [0, 1] at x (lattice units), smooth, repeating every `period` lattice
// cells (a whole number) so that it wraps with the world frame.
float valueNoise2(vec2 x, vec2 period, uint seed) {
  vec2 i = floor(x), t = x - i;
  vec2 u = t * t * (3.0 - 2.0 * t);
  uvec2 lo = uvec2(mod(i, period)), hi = uvec2(mod(i + 1.0, period));
  float a = latticeHash(lo.x, lo.y, seed), b = latticeHash(hi.x, lo.y, seed);
  float c = latticeHash(lo.x, hi.y, seed), d = latticeHash(hi.x, hi.y, seed);
  return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

// Lattice cells per world-frame period for a feature about `metres` across.
float frameCells(float metres) {
  return max(1.0, round(float(kMaterialFrameTiles) / materialFrame.x / metres));
}

// Colour that varies over the terrain (terrain.materials.variation, terrainLayers.z):
// patches at two sizes (about 60 and 15 m) in the rock (greyer or warmer, darker or
// brighter) and the ground (lusher or drier), and on steep rock dark streaks down the
// fall line (about 3 m across and 40 m long, where water runs), each faded out where it
// spans less than about two pixels (footprint, metres). world: the point in the world
// frame (x and z wrapped); n: the shading normal. The factors on the rock's and the
// ground's albedos: 1 with no variation.
struct TerrainVariation {
  vec3 rock, ground;
};

TerrainVariation terrainVariation(vec3 world, vec3 n, float footprint) {
  float period = float(kMaterialFrameTiles) / materialFrame.x;
  float bigCells = frameCells(60.0), smallCells = frameCells(15.0), streakCells = frameCells(3.0);
  float big = valueNoise2(world.xz * (bigCells / period), vec2(bigCells), 0x9e3779b9u);
  float small = valueNoise2(world.xz * (smallCells / period), vec2(smallCells), 0x7f4a7c15u);
  float fadeBig = 1.0 - smoothstep(0.25, 0.5, footprint * bigCells / period);
  float fadeSmall = 1.0 - smoothstep(0.25, 0.5, footprint * smallCells / period);
  vec3 tint = mix(vec3(0.86, 0.92, 1.0), vec3(1.12, 1.0, 0.86), big);
  vec3 rock = mix(vec3(1.0), tint * (0.5 + big), fadeBig) * (1.0 + fadeSmall * 0.5 * (small - 0.5));
  vec3 ground = mix(vec3(1.0), mix(vec3(0.7, 0.85, 0.62), vec3(1.35, 1.2, 0.8), big), fadeBig) *
                (1.0 + fadeSmall * 0.3 * (small - 0.5));
  // Streaks: the two vertical projections, weighed by how squarely the face looks along
  // each axis.
  float steep = smoothstep(0.35, 0.75, 1.0 - n.y);
  float fadeStreak = steep * (1.0 - smoothstep(0.25, 0.5, footprint * streakCells / period));
  float alongY = world.y / 40.0;
  float sx = valueNoise2(vec2(world.x * (streakCells / period), alongY), vec2(streakCells, 1e6), 0x85ebca6bu);
  float sz = valueNoise2(vec2(world.z * (streakCells / period), alongY), vec2(streakCells, 1e6), 0xc2b2ae35u);
  float wz = n.z * n.z, wx = n.x * n.x;
  float streak = (sx * wz + sz * wx) / max(wx + wz, 1e-6);
  rock *= 1.0 - 0.65 * fadeStreak * smoothstep(0.55, 0.85, streak);
  float w = terrainLayers.z;
  return TerrainVariation(mix(vec3(1.0), rock, w), mix(vec3(1.0), ground, w));
}

TerrainMaterial terrainMaterial(vec3 p, vec3 n, Footprint f) {
  TerrainMaterial m;
  if (terrainAlbedo.w > 0.5) {  // the scene fixed a constant albedo
    m.albedo = terrainAlbedo.rgb;
    m.roughness = 1.0;
    m.plainAlbedo = m.albedo;
    return m;
  }
  // Height within the map's own range (its box), whatever the units of its samples: a
  // DEM in metres and a PNG that uses a sliver of 16 bits get snow on their tops alike.
  float heightFrac = clamp((p.y - terrainMin.y) / max(terrainMax.y - terrainMin.y, 1e-6), 0.0, 1.0);
  float flatness = n.y;
  vec3 grass = vec3(0.10, 0.17, 0.04);
  vec3 dryGrass = vec3(0.24, 0.22, 0.09);
  vec3 rock = vec3(0.19, 0.175, 0.16);
  vec3 scree = vec3(0.29, 0.275, 0.25);
  vec3 snow = vec3(0.85, 0.88, 0.92);
  vec3 ground = mix(grass, dryGrass, smoothstep(0.2, 0.55, heightFrac));
  vec3 stone = mix(rock, scree, smoothstep(0.55, 0.8, flatness));
  float grassAmount = smoothstep(0.78, 0.9, flatness);

  // The shape's masks (terrain/masks.h), half a level coarser than the footprint:
  // curvature and flow describe a neighbourhood, not a sample.
  vec2 mapSize = vec2(terrainSize.xy);
  vec2 uvMap = ((p.xz - terrainGrid.xy) / terrainGrid.zw + 0.5) / mapSize;
  float footprintSamples = max(length(f.dPdx.xz / terrainGrid.zw), length(f.dPdy.xz / terrainGrid.zw));
  vec2 shape = textureLod(uMasks, uvMap, max(log2(max(footprintSamples, 1e-6)), 0.0) + 0.5).rg;
  float concavity = shape.x, flow = shape.y;
  vec3 world = vec3(p.x + materialFrame.y, p.y + camForward.w, p.z + materialFrame.w);
  // Wet ground where flow gathers: valley floors and gullies, greener and darker.
  float wet = materialRules.z * smoothstep(0.35, 0.6, flow);
  ground = mix(ground, grass * vec3(0.75, 0.9, 0.6), wet);
  stone *= 1.0 - 0.3 * wet;
  grassAmount = max(grassAmount, wet * smoothstep(0.6, 0.8, flatness));
  // Scree where the slope turns concave at a cliff's foot.
  float screeAmount = materialRules.w * smoothstep(0.02, 0.12, concavity) * smoothstep(0.35, 0.6, flatness) *
                      (1.0 - smoothstep(0.85, 0.95, flatness));
  stone = mix(stone, scree, screeAmount);
  grassAmount *= 1.0 - screeAmount;
  // Strata: bands of rock on steep ground, two periods (9 and 3.7 m) so that they do
  // not read as contour lines, wavering, each faded where it spans less than about two
  // pixels.
  float footprintY = max(abs(f.dPdx.y), abs(f.dPdy.y));
  float wobble = 2.0 * sin(wrapped(0.011) * world.x + wrapped(0.007) * world.z);
  float band = 0.65 * sin(2.0 * kPi * world.y / 9.0 + wobble) * (1.0 - smoothstep(0.25, 0.5, footprintY / 9.0)) +
               0.35 * sin(2.0 * kPi * world.y / 3.7 + 1.7 * wobble) * (1.0 - smoothstep(0.25, 0.5, footprintY / 3.7));
  stone *= 1.0 + 0.3 * materialRules.y * band * (1.0 - smoothstep(0.5, 0.8, flatness));
  TerrainVariation variation = terrainVariation(world, n, max(length(f.dPdx), length(f.dPdy)));
  stone *= variation.rock;
  ground *= variation.ground;
  // Snow settles on flat, concave and shaded ground, above a snow line that wavers.
  vec2 across = n.xz / max(length(n.xz), 1e-6), toSun = sunDirection.xz / max(length(sunDirection.xz), 1e-6);
  float shade = clamp(-dot(across, toSun), 0.0, 1.0) * smoothstep(0.02, 0.3, 1.0 - flatness);
  float deposit = smoothstep(0.0, 0.1, concavity) * flatness;
  float waver = sin(wrapped(0.0023) * world.x + 1.7 * sin(wrapped(0.0031) * world.z)) *
                sin(wrapped(0.0029) * world.z + 1.3 * sin(wrapped(0.0019) * world.x));
  float snowLine = materialRules.x + 0.1 * (1.0 - flatness) - 0.06 * deposit - 0.05 * shade + 0.04 * waver;
  float snowAmount = smoothstep(snowLine, snowLine + 0.08, heightFrac) * smoothstep(0.55, 0.75, flatness);
  vec3 plain = mix(mix(stone, ground, grassAmount), snow, snowAmount);
#if defined(HAS_MATERIAL_TEXTURES)
  if (ON_MATERIAL_TEXTURES) {
    Biplanar b = biplanarMapping((p + materialFrame.yzw) * materialFrame.x, n, f, materialFrame.x);
    // The palette sets the large-scale colour, the textures the detail around it. A layer
    // that the mix below weighs 0 is not read.
    if ((1.0 - grassAmount) * (1.0 - snowAmount) > 0.0) stone *= biplanar(uRockTexture, b) / kRockMean;
    if (grassAmount * (1.0 - snowAmount) > 0.0) ground *= biplanar(uGrassTexture, b) / kGrassMean;
    if (snowAmount > 0.0) snow *= biplanar(uSnowTexture, b) / kSnowMean;
  }
#endif
  m.albedo = mix(mix(stone, ground, grassAmount), snow, snowAmount);
  float slope = sqrt(max(1.0 - n.y * n.y, 0.0)) / max(n.y, 1e-3);
  m.albedo = forestTint(p, slope, m.albedo);
  m.plainAlbedo = forestTint(p, slope, plain);
#if defined(HAS_COLOUR_MAP)
  if (ON_COLOUR_MAP) {
    // The image sets the colour; the material textures keep their detail on it, as the
    // ratio of the textured palette's luminance to the plain one's.
    vec2 extent = terrainGrid.zw * vec2(terrainSize.zw);
    vec3 photo = textureGrad(uColourMap, (p.xz - terrainGrid.xy) / extent, f.dPdx.xz / extent, f.dPdy.xz / extent).rgb;
    float detail = luminance709(m.albedo) / max(luminance709(plain), 1e-4);
    m.albedo = mix(m.albedo, photo * detail, terrainLayers.x);
  }
#endif
  m.roughness = mix(mix(0.8, 0.95, grassAmount), 0.55, snowAmount);
  return m;
}

// The terrain as a Surface (lighting/surface.glsl): a rough dielectric. p: camera-relative
// hit point; n: shading normal; f: the pixel's footprint on the surface. plainAlbedo:
// the albedo without the filtered textures' detail (TerrainMaterial).
Surface terrainSurface(vec3 p, vec3 n, Footprint f, out vec3 plainAlbedo) {
  // The materials follow the smooth surface; the light sees its micro-relief.
  TerrainMaterial m = terrainMaterial(p, n, f);
  plainAlbedo = m.plainAlbedo;
  return Surface(p, terrainDetailNormal(p, n, f), m.albedo, vec3(0.04), m.roughness, true);
}
