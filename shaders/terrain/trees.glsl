// The vegetation of terrain.scatter on the GPU: where terrain/scatter.glsl puts the trees,
// a ray walks the cells of each layer's grid that it crosses (a 2D DDA, Amanatides & Woo
// 1987) from where it first comes within the highest crown's height of the ground
// (found by the terrain march itself, on the ray lowered by that height) and solves each
// cell's tree (crown and trunk) exactly; a tree stays within its cell, so the first one
// met in a cell is the layer's nearest. src/terrain/scatter.h walks the same cells in double for the
// tests. Beyond terrain.scatter_distance no tree is traced: the ground there takes the
// colour they average to (lighting/tree_shading.glsl forestTint).

struct TreeHit {
  bool hit;
  float t;
  vec3 centre, radii;  // the crown's, camera-relative metres (the trunk stands on its axis)
  int layer;
};

TreeHit treeMiss() { return TreeHit(false, kBig, vec3(0.0), vec3(1.0), 0); }

#if defined(HAS_SCATTER)
#define real float
#include "terrain/scatter.glsl"
#undef real

// The crown in cell lc of layer L (cells counted from the eye's), camera-relative; false
// where the cell has no tree (none beyond the map, under water, or where the ground does
// not suit the layer).
#if defined(HAS_SCATTER_TABLE)
// Read from the table baked for the terrain (src/terrain/scatter.h ScatterTable: the
// tree's foot within the cell, its ground over the map's lowest height, and its size, 0
// for none), where drawing it here cost four hashes and the ground's patch.
layout(binding = kUnitScatterTable) uniform sampler2DArray uScatterTable;
// Its blocks of kScatterBlockCells x kScatterBlockCells cells: the highest tree top in
// each, metres over the map's lowest height (a huge negative number for none).
layout(binding = kUnitScatterBlocks) uniform sampler2DArray uScatterBlocks;

// Whether the ray passes over every tree of cell's block of layer L on its way through
// the block, from tIn (where it entered the cell); if so, tOut is where it leaves the
// block, and cell and next the cell it enters there and its boundaries' t, as the walk
// keeps them. o, d, inv: the walk's ray in cells (walkTreesOfKind).
bool overTreeBlock(int L, vec3 ro, vec3 rd, vec2 o, vec2 d, vec2 inv, float tIn, inout ivec2 cell,
                   inout vec2 next, out float tOut) {
  ivec2 texel = scatterTable[L].xy + cell;
  ivec2 block = ivec2(floor(vec2(texel) / float(kScatterBlockCells)));
  ivec2 blocks = textureSize(uScatterBlocks, 0).xy;
  bool onTable = all(greaterThanEqual(block, ivec2(0))) && all(lessThan(block, blocks));
  float top = onTable ? texelFetch(uScatterBlocks, ivec3(block, L), 0).r : -1e30;
  // The block's square in the walk's cells, and where the ray leaves it.
  vec2 lo = vec2(block * kScatterBlockCells - scatterTable[L].xy), hi = lo + float(kScatterBlockCells);
  vec2 exits = (mix(lo, hi, step(0.0, d)) - o) * inv;
  tOut = min(exits.x, exits.y);
  // The ray's lowest point over the block is at one end; the margin covers the
  // heights' float rounding.
  float yLow = min(ro.y + rd.y * tIn, ro.y + rd.y * tOut);
  float topCam = top + terrainMin.w;
  if (yLow <= topCam + 1e-3 + 1e-6 * abs(topCam)) return false;
  // The cell beyond the face the ray leaves by.
  ivec2 l = ivec2(lo), h = ivec2(hi) - 1;
  vec2 at = o + d * tOut;
  if (exits.x <= exits.y) {
    cell = ivec2(d.x > 0.0 ? h.x + 1 : l.x - 1, clamp(int(floor(at.y)), l.y, h.y));
  } else {
    cell = ivec2(clamp(int(floor(at.x)), l.x, h.x), d.y > 0.0 ? h.y + 1 : l.y - 1);
  }
  next = (vec2(cell) + step(0.0, d) - o) * inv;
  return true;
}

bool treeInCell(int L, ivec2 lc, out vec3 centre, out vec3 radii) {
  vec4 shape = scatterShape[L];  // spacing, density, height, crown width
  ivec2 texel = scatterTable[L].xy + lc;
  if (any(lessThan(texel, ivec2(0))) || any(greaterThanEqual(texel, scatterTable[L].zw))) return false;
  vec4 tree = texelFetch(uScatterTable, ivec3(texel, L), 0);
  if (tree.w <= 0.0) return false;
  vec2 xz = (vec2(lc) + tree.xy) * shape.x - scatterEyeOffset[L].xy;
  vec3 crown = scatterCrown(int(scatterGround[L].w), shape.z * tree.w, shape.w * tree.w);
  centre = vec3(xz.x, tree.z + terrainMin.w + crown.x, xz.y);
  radii = crown.yzy;
  return true;
}
#else
// The trees are drawn here: no table of their blocks to skip by.
bool overTreeBlock(int L, vec3 ro, vec3 rd, vec2 o, vec2 d, vec2 inv, float tIn, inout ivec2 cell,
                   inout vec2 next, out float tOut) {
  tOut = 0.0;
  return false;
}

bool treeInCell(int L, ivec2 lc, out vec3 centre, out vec3 radii) {
  vec4 shape = scatterShape[L];  // spacing, density, height, crown width
  float variation = scatterLook[L].w;
  ivec2 gc = scatterEyeCell[L].xy + lc;
  vec4 tree = scatterCellTree(gc.x, gc.y, uint(scatterEyeCell[L].z), shape.x, shape.w, variation);
  if (tree.w >= shape.y) return false;
  vec2 xz = (vec2(lc) + tree.xz) * shape.x - scatterEyeOffset[L].xy;
  vec2 g = (xz - terrainGrid.xy) / terrainGrid.zw;
  if (any(lessThan(g, vec2(0.0))) || any(greaterThan(g, vec2(terrainSize.zw)))) return false;
  ivec2 c = min(ivec2(g), terrainSize.zw - 1);
  vec4 corners = cellCorners(c);
  float ground = patchHeight(corners, g - vec2(c));
  vec2 slope = patchGradient(corners, g - vec2(c)) / terrainGrid.zw;
  vec4 rule = scatterGround[L];
  if (tree.w >= shape.y * scatterSuitability(length(slope), ground, rule.x, rule.y, rule.z)) return false;
  if (ground < waterLevel.x) return false;
  vec3 crown = scatterCrown(int(rule.w), shape.z * tree.y, shape.w * tree.y);
  centre = vec3(xz.x, ground + crown.x, xz.y);
  radii = crown.yzy;
  return true;
}
#endif

// The nearest crown of the layers of one kind (a constant at each call, so that each
// walk solves one kind of crown: llvmpipe would run both solvers in every cell) on the
// ray with t in [tStart, best.t), walking every cell of each layer that the span crosses
// (at most its extent in cells along x and z, plus one; 4096 at most).
TreeHit walkTreesOfKind(int kind, vec3 ro, vec3 rd, float tStart, TreeHit best) {
  for (int L = 0; L < scatterCount.x; ++L) {
    float spacing = scatterShape[L].x;
    vec2 o = (ro.xz + scatterEyeOffset[L].xy) / spacing;  // in cells from the eye's cell's corner
    vec2 d = rd.xz / spacing;
    ivec2 cell = ivec2(floor(o + d * tStart));
    vec2 inv = safeInverse(d);
    ivec2 stepDir = ivec2(d.x >= 0.0 ? 1 : -1, d.y >= 0.0 ? 1 : -1);
    vec2 next = (vec2(cell) + step(0.0, d) - o) * inv;  // t of the next cell boundary per axis
    vec2 delta = abs(inv);
    int spanCells = int(scatterGround[L].w) != kind
                        ? 0
                        : int(min(ceil((best.t - tStart) * (abs(d.x) + abs(d.y))), 4096.0)) + 2;
    float tIn = tStart;  // where the ray enters the cell
    for (int i = 0; i < spanCells; ++i) {
      // Over a whole block of trees at once, where the ray passes above its highest.
      float tOut;
      if (overTreeBlock(L, ro, rd, o, d, inv, tIn, cell, next, tOut)) {
        if (tOut >= best.t) break;
        tIn = tOut;
        continue;
      }
      vec3 c, r;
      if (treeInCell(L, cell, c, r)) {
        float te = treeEntry(kind, ro, rd, c, r);
        if (te >= tStart && te < best.t) best = TreeHit(true, te, c, r, L);
      }
      float tExit = min(next.x, next.y);
      if (tExit >= best.t) break;  // the crown met here, or the end of the span
      tIn = tExit;
      if (next.x < next.y) {
        next.x += delta.x;
        cell.x += stepDir.x;
      } else {
        next.y += delta.y;
        cell.y += stepDir.y;
      }
    }
  }
  return best;
}

// The nearest crown on the ray with t in [tStart, tEnd], conifers' layers first.
TreeHit walkTrees(vec3 ro, vec3 rd, float tStart, float tEnd) {
  TreeHit best = treeMiss();
  best.t = tEnd;
  best = walkTreesOfKind(kTreeConifer, ro, rd, tStart, best);
  return walkTreesOfKind(kTreeBroadleaf, ro, rd, tStart, best);
}

// A primary or reflected ray's trees before tEnd (the nearest other surface's t).
TreeHit traceTrees(vec3 ro, vec3 rd, float tEnd, int budget) {
  if (!ON_SCATTER) return treeMiss();
  tEnd = min(tEnd, scatterView.x);
  // No crown rises more than scatterView.y over its foot: the span before the ray comes
  // that close to the terrain holds none.
  TerrainHit band = marchTerrain(ro - vec3(0.0, scatterView.y, 0.0), rd, tEnd, budget, true);
  if (!band.hit && !band.exhausted) return treeMiss();
  return walkTrees(ro, rd, band.hit ? band.t : 0.0, tEnd);
}

// Whether a crown blocks the light from o (a point near the ground) along l within reach:
// every cell up to where the ray has climbed the highest crown over o's ground, for a sun
// down to about 3 degrees (the floor of l.y below). A walk cut at 24 cells a layer left
// the trees' shadows short under a sun lower than about 12 degrees; walking them all
// costs nothing measurable under the forest's own sun and 1.4% under a 7.5 degree one,
// where it darkens 13 of 230400 pixels at 640x360 (docs/benchmarks.md).
bool treeShadowed(vec3 o, vec3 l, float reach) {
  if (!ON_SCATTER) return false;
  if (o.y - terrainHeightAt(o.xz) > scatterView.y) return false;
  float tEnd = min(reach, 2.0 * scatterView.y / max(l.y, 0.05));
  return walkTrees(o, l, 0.0, tEnd).hit;
}

// The occlusion of the sky at a point on the ground by the crown of its own cell: as
// much as half the sky under the crown's middle, falling off with the distance from its
// axis over the crown's radius.
float treeAO(vec3 p) {
  if (!ON_SCATTER) return 1.0;
  float ao = 1.0;
  for (int L = 0; L < scatterCount.x; ++L) {
    ivec2 cell = ivec2(floor((p.xz + scatterEyeOffset[L].xy) / scatterShape[L].x));
    vec3 c, r;
    if (!treeInCell(L, cell, c, r)) continue;
    vec2 off = (p.xz - c.xz) / (1.5 * r.x);
    // The crown's top (the cone's apex, the ellipsoid's) and its depth.
    float top = c.y + r.y, depth = scatterGround[L].w == 0.0 ? r.y : 2.0 * r.y;
    ao *= 1.0 - 0.5 * exp(-dot(off, off)) * clamp((top - p.y) / depth, 0.0, 1.0);
  }
  return ao;
}

#else
TreeHit traceTrees(vec3 ro, vec3 rd, float tEnd, int budget) { return treeMiss(); }
bool treeShadowed(vec3 o, vec3 l, float reach) { return false; }
float treeAO(vec3 p) { return 1.0; }
#endif
