// Vegetation placement (terrain/scatter.h, the C++ instance of shaders/terrain/
// scatter.glsl): known answers on flat ground, every crown inside its cell, and the exact
// reference's walk against brute force over every cell near the ray.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/ids.h"
#include "terrain/scatter.h"
#include "test_util.h"

using namespace terra;

namespace {

TerrainDesc flatDesc() {
  TerrainDesc d;
  d.sizeMetres = {640.0, 640.0};
  d.heightRangeMetres = {100.0, 200.0};
  return d;
}

// Two layers: dense conifers on the default 12 m cells, broadleaves on 17 m ones.
TerrainDesc twoLayerDesc() {
  TerrainDesc d = flatDesc();
  ScatterLayerDesc a, b;
  a.density = 0.8;
  b.kind = TreeKind::Broadleaf;
  b.spacingMetres = 17.0;
  b.heightMetres = 11.0;
  b.seed = 3;
  d.scatter = {a, b};
  return d;
}

}  // namespace

TEST(Scatter, OnFlatGroundEveryCellHoldsItsTreeAtItsKnownHeight) {
  const Heightfield hf = makeFlatHeightfield(65, 65, 0.5f);  // 150 m everywhere
  TerrainDesc d = flatDesc();
  ScatterLayerDesc layer;
  layer.density = 1.0;
  layer.variation = 0.0;
  layer.spacingMetres = 10.0;
  layer.heightMetres = 12.0;
  d.scatter = {layer};
  const TerrainFrame f = TerrainFrame::from(d, hf);
  for (int i = -30; i < 30; i += 7)
    for (int j = -30; j < 30; j += 5) {
      const auto crown = treeInCell(layer, hf, f, std::nullopt, i, j);
      ASSERT_TRUE(crown) << i << "," << j;
      // A conifer's crown: a cone from 0.15 h over the ground up to the tree's height,
      // 0.4 h across at its base.
      EXPECT_NEAR(crown->centre.y, 150.0 + 0.15 * 12.0, 1e-9);
      EXPECT_NEAR(crown->radii.y, 0.85 * 12.0, 1e-9);
      EXPECT_NEAR(crown->radii.x, 0.5 * 0.4 * 12.0, 1e-9);
      // Straight down onto the crown's axis: its apex; 2 m off the axis, the cone's
      // flank, where its radius is 2 m: 2 / 2.4 of the way down its 10.2 m.
      const glm::dvec3 above(crown->centre.x, 400.0, crown->centre.z);
      const TreeRayHit hit = intersectTreesReference(d, hf, f, above, {0.0, -1.0, 0.0}, 1e9);
      ASSERT_TRUE(hit.hit);
      EXPECT_NEAR(hit.t, 400.0 - 162.0, 1e-6);
      const TreeRayHit flank = intersectTreesReference(d, hf, f, above + glm::dvec3(2.0, 0.0, 0.0),
                                                       {0.0, -1.0, 0.0}, 1e9);
      ASSERT_TRUE(flank.hit);
      EXPECT_NEAR(flank.t, 400.0 - (162.0 - 10.2 * 2.0 / 2.4), 1e-6);
      // This crown alone from the side, 1 m over its base: the flank where the radius is
      // 2.4 (1 - 1 / 10.2); from below, the base disc.
      const glm::dvec3 side(crown->centre.x - 30.0, crown->centre.y + 1.0, crown->centre.z);
      EXPECT_NEAR(scatter::crownEntry(0, side, {1.0, 0.0, 0.0}, crown->centre, crown->radii),
                  30.0 - 2.4 * (1.0 - 1.0 / 10.2), 1e-6);
      const glm::dvec3 below(crown->centre.x + 1.0, crown->centre.y - 1.0, crown->centre.z);
      EXPECT_NEAR(scatter::crownEntry(0, below, {0.0, 1.0, 0.0}, crown->centre, crown->radii), 1.0,
                  1e-9);
    }
  // The trunk of the last of them: a cylinder 1.8% of the 12 m height in radius on the
  // crown's axis, from under the foot (at 150 m) to 0.3 of the height. From the side,
  // 1 m over the foot, the ray meets it at its radius; over the trunk's top it passes
  // under the crown's base disc to the next cells; the reference walk finds it too.
  const auto crown = treeInCell(layer, hf, f, std::nullopt, 0, 0);
  ASSERT_TRUE(crown);
  const glm::dvec3 trunk = scatter::scatterTrunk(0, crown->centre, crown->radii);
  EXPECT_NEAR(trunk.x, 0.018 * 12.0, 1e-9);
  EXPECT_NEAR(trunk.z, 150.0 + 0.3 * 12.0, 1e-9);
  EXPECT_LT(trunk.y, 150.0);
  const glm::dvec3 beside(crown->centre.x - 3.0, 151.0, crown->centre.z);
  EXPECT_NEAR(scatter::trunkEntry(beside, {1.0, 0.0, 0.0}, crown->centre, trunk), 3.0 - trunk.x,
              1e-9);
  EXPECT_NEAR(scatter::treeEntry(0, beside, {1.0, 0.0, 0.0}, crown->centre, crown->radii),
              3.0 - trunk.x, 1e-9);
  EXPECT_EQ(scatter::trunkEntry(beside + glm::dvec3(0.0, 0.0, 1.0), {1.0, 0.0, 0.0}, crown->centre,
                                trunk),
            -1.0);
  EXPECT_EQ(scatter::trunkEntry(beside + glm::dvec3(0.0, 4.0, 0.0), {1.0, 0.0, 0.0}, crown->centre,
                                trunk),
            -1.0);
  const TreeRayHit atTrunk = intersectTreesReference(d, hf, f, beside, {1.0, 0.0, 0.0}, 1e9);
  ASSERT_TRUE(atTrunk.hit);
  EXPECT_NEAR(atTrunk.t, 3.0 - trunk.x, 1e-9);
  // Beyond the map, under water and on ground outside the altitude band: none.
  EXPECT_FALSE(treeInCell(layer, hf, f, std::nullopt, 40, 0));
  EXPECT_FALSE(treeInCell(layer, hf, f, 151.0, 0, 0));
  layer.altitudeMetres = {200.0, 300.0};
  EXPECT_FALSE(treeInCell(layer, hf, f, std::nullopt, 0, 0));
}

TEST(Scatter, CrownsStayInTheirCellsAndDensityIsTheShareOfCellsWithATree) {
  const Heightfield hf = test::randomHeightfield(65, 65, 4);
  TerrainDesc d = flatDesc();
  ScatterLayerDesc layer;
  layer.kind = TreeKind::Broadleaf;
  layer.density = 0.4;
  layer.maxSlope = 100.0;  // every slope suits it
  layer.spacingMetres = 9.0;
  layer.heightMetres = 7.0;  // crowns of up to 0.7 x 7 x 1.3 = 6.4 m across
  const TerrainFrame f = TerrainFrame::from(d, hf);
  int cells = 0, trees = 0;
  for (int i = -35; i < 35; ++i)
    for (int j = -35; j < 35; ++j) {
      ++cells;
      const auto crown = treeInCell(layer, hf, f, std::nullopt, i, j);
      if (!crown) continue;
      ++trees;
      EXPECT_GE(crown->centre.x - crown->radii.x, i * 9.0 - 1e-9);
      EXPECT_LE(crown->centre.x + crown->radii.x, (i + 1) * 9.0 + 1e-9);
      EXPECT_GE(crown->centre.z - crown->radii.z, j * 9.0 - 1e-9);
      EXPECT_LE(crown->centre.z + crown->radii.z, (j + 1) * 9.0 + 1e-9);
    }
  EXPECT_NEAR(double(trees) / cells, 0.4, 0.03);
}

TEST(Scatter, TheReferenceWalkFindsTheNearestCrownOfAllCells) {
  const Heightfield hf = test::randomHeightfield(65, 65, 9);
  TerrainDesc d = twoLayerDesc();
  for (ScatterLayerDesc& l : d.scatter) l.maxSlope = 100.0;  // every slope suits them
  const TerrainFrame f = TerrainFrame::from(d, hf);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 300; ++n) {
    const glm::dvec3 o(200.0 * u(rng), 230.0 + 20.0 * u(rng), 200.0 * u(rng));
    const glm::dvec3 dir =
        glm::normalize(glm::dvec3(u(rng), -0.15 - 0.3 * std::abs(u(rng)), u(rng)));
    const TreeRayHit walk = intersectTreesReference(d, hf, f, o, dir, 1e9);
    // Brute force: every cell of both layers within the map.
    double best = 1e30;
    for (const ScatterLayerDesc& l : d.scatter)
      for (int i = -40; i <= 40; ++i)
        for (int j = -40; j <= 40; ++j)
          if (auto crown = treeInCell(l, hf, f, std::nullopt, i, j)) {
            const double t = scatter::treeEntry(int(l.kind), o, dir, crown->centre, crown->radii);
            if (t >= 0.0) best = std::min(best, t);
          }
    ASSERT_EQ(walk.hit, best < 1e30) << n;
    if (walk.hit) {
      ++hits;
      EXPECT_NEAR(walk.t, best, 1e-9) << n;
    }
  }
  EXPECT_GT(hits, 100);
}

// The table the shader reads the trees from (ScatterTable): each cell's texel is its
// tree (its foot within the cell, its ground over the map's lowest height, its size), 0
// where it has none, over every cell that can hold one; a map of too many cells goes
// without (the shader then draws the trees itself).
TEST(Scatter, TheTableHoldsEveryCellsTreeAndOnlyThose) {
  const Heightfield hf = test::randomHeightfield(65, 65, 6);
  TerrainDesc d = twoLayerDesc();
  d.scatter[0].maxSlope = 1.2;
  d.scatter[1].altitudeMetres = {0.0, 160.0};
  d.waterLevelMetres = 120.0;
  const TerrainFrame f = TerrainFrame::from(d, hf);
  ASSERT_TRUE(scatterTableFits(d));
  const ScatterTable table = bakeScatterTable(d, hf, f);
  ASSERT_EQ(table.cells.size(), 2u);
  int trees = 0, empty = 0;
  for (size_t L = 0; L < 2; ++L) {
    const ScatterLayerDesc& l = d.scatter[L];
    // The map, 640 m from -320 m, in cells of 12 and 17 m.
    const glm::ivec2 origin = table.originCell[L];
    EXPECT_EQ(origin, glm::ivec2(int(std::floor(-320.0 / l.spacingMetres))));
    EXPECT_EQ(table.cells[L], glm::ivec2(int(std::floor(320.0 / l.spacingMetres))) - origin + 1);
    // Cells a ring beyond the table hold no tree: it misses none.
    for (int i = origin.x - 2; i < origin.x + table.cells[L].x + 2; ++i)
      for (int j = origin.y - 2; j < origin.y + table.cells[L].y + 2; ++j) {
        const auto foot = treeFootInCell(l, hf, f, d.waterLevelMetres, i, j);
        const glm::ivec2 t = glm::ivec2(i, j) - origin;
        const bool inTable =
            t.x >= 0 && t.y >= 0 && t.x < table.cells[L].x && t.y < table.cells[L].y;
        if (!inTable) {
          EXPECT_FALSE(foot) << L << ": " << i << "," << j;
          continue;
        }
        const float* texel =
            table.texels.data() + ((L * table.size.y + t.y) * table.size.x + t.x) * 4;
        if (!foot) {
          ++empty;
          EXPECT_EQ(texel[3], 0.0f);
          continue;
        }
        ++trees;
        EXPECT_FLOAT_EQ(texel[0], float(foot->x));
        EXPECT_FLOAT_EQ(texel[1], float(foot->y));
        EXPECT_NEAR(texel[2], foot->z - f.lo, 1e-4);
        EXPECT_FLOAT_EQ(texel[3], float(foot->w));
        EXPECT_GT(texel[3], 0.0f);
      }
  }
  EXPECT_GT(trees, 1000);
  EXPECT_GT(empty, 500);  // the slope, the altitude band and the water each leave some bare
  // Each block's top is the highest tree top in it (a tree's top: its height over its
  // foot), or none.
  const int n = ids::kScatterBlockCells;
  ASSERT_EQ(table.blockSize, (table.size + n - 1) / n);
  int blocksWithTrees = 0;
  for (size_t L = 0; L < 2; ++L)
    for (int bj = 0; bj < table.blockSize.y; ++bj)
      for (int bi = 0; bi < table.blockSize.x; ++bi) {
        float top = kNoTreeTop;
        for (int j = bj * n; j < std::min((bj + 1) * n, table.size.y); ++j)
          for (int i = bi * n; i < std::min((bi + 1) * n, table.size.x); ++i) {
            const float* texel =
                table.texels.data() + ((L * table.size.y + j) * table.size.x + i) * 4;
            if (texel[3] > 0.0f)
              top = std::max(top, texel[2] + float(d.scatter[L].heightMetres) * texel[3]);
          }
        EXPECT_EQ(table.blockTops[(L * table.blockSize.y + bj) * table.blockSize.x + bi], top)
            << L << ": block " << bi << "," << bj;
        blocksWithTrees += top > kNoTreeTop;
      }
  EXPECT_GT(blocksWithTrees, 20);
  TerrainDesc huge = d;
  huge.sizeMetres = {1e6, 1e6};
  EXPECT_FALSE(scatterTableFits(huge));
  TerrainDesc strip = d;
  strip.sizeMetres = {1e6, 10.0};
  EXPECT_FALSE(scatterTableFits(strip)) << "a side beyond GL's least texture size";
}
