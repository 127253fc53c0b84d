#include "terrain/scatter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/ids.h"
#include "terrain/surface.h"

namespace terra {

std::optional<glm::dvec4> treeFootInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                         const TerrainFrame& frame,
                                         std::optional<double> waterLevel, int i, int j) {
  const double spacing = layer.spacingMetres, width = layer.crownWidth();
  const glm::dvec4 tree =
      scatter::scatterCellTree(i, j, uint32_t(layer.seed), spacing, width, layer.variation);
  if (tree.w >= layer.density) return std::nullopt;
  const double x = (i + tree.x) * spacing, z = (j + tree.z) * spacing;
  const glm::dvec2 g = (glm::dvec2(x, z) - frame.minCorner) / frame.cellMetres;
  if (g.x < 0.0 || g.y < 0.0 || g.x > hf.cellsX() || g.y > hf.cellsZ()) return std::nullopt;
  const int cx = std::min(int(g.x), hf.cellsX() - 1), cz = std::min(int(g.y), hf.cellsZ() - 1);
  const glm::dvec4 corners(frame.worldHeight(hf.at(cx, cz)), frame.worldHeight(hf.at(cx + 1, cz)),
                           frame.worldHeight(hf.at(cx, cz + 1)),
                           frame.worldHeight(hf.at(cx + 1, cz + 1)));
  const glm::dvec2 uv = g - glm::dvec2(cx, cz);
  const double ground = surface::patchHeight(corners, uv);
  const glm::dvec2 slope = surface::patchGradient(corners, uv) / frame.cellMetres;
  const double suit = scatter::scatterSuitability(glm::length(slope), ground, layer.maxSlope,
                                                  layer.altitudeMetres.x, layer.altitudeMetres.y);
  if (tree.w >= layer.density * suit) return std::nullopt;
  if (waterLevel && ground < *waterLevel) return std::nullopt;
  return glm::dvec4(tree.x, tree.z, ground, tree.y);
}

std::optional<TreeCrown> treeInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                    const TerrainFrame& frame, std::optional<double> waterLevel,
                                    int i, int j) {
  const std::optional<glm::dvec4> foot = treeFootInCell(layer, hf, frame, waterLevel, i, j);
  if (!foot) return std::nullopt;
  const double spacing = layer.spacingMetres, size = foot->w;
  const glm::dvec3 crown =
      scatter::scatterCrown(int(layer.kind), layer.heightMetres * size, layer.crownWidth() * size);
  return TreeCrown{{(i + foot->x) * spacing, foot->z + crown.x, (j + foot->y) * spacing},
                   {crown.y, crown.z, crown.y}};
}

glm::ivec2 scatterTableCells(const ScatterLayerDesc& layer, const TerrainFrame& frame,
                             const Heightfield& hf, glm::ivec2* origin) {
  // A tree's foot lies within its cell, so the cells whose square meets the map.
  const glm::dvec2 lo = frame.minCorner,
                   hi = frame.minCorner + glm::dvec2(hf.cellsX(), hf.cellsZ()) * frame.cellMetres;
  const glm::ivec2 first(glm::floor(lo / layer.spacingMetres)),
      last(glm::floor(hi / layer.spacingMetres));
  if (origin) *origin = first;
  return last - first + 1;
}

bool scatterTableFits(const TerrainDesc& terrain) {
  for (const ScatterLayerDesc& l : terrain.scatter) {
    const glm::dvec2 cells = glm::ceil(terrain.sizeMetres / l.spacingMetres) + 2.0;
    if (cells.x * cells.y > double(kMaxScatterTableTexels) ||
        std::max(cells.x, cells.y) > kMaxScatterTableSide)
      return false;
  }
  return true;
}

ScatterTable bakeScatterTable(const TerrainDesc& terrain, const Heightfield& hf,
                              const TerrainFrame& frame) {
  ScatterTable table;
  for (const ScatterLayerDesc& l : terrain.scatter) {
    glm::ivec2 origin;
    const glm::ivec2 cells = scatterTableCells(l, frame, hf, &origin);
    TM_CHECK_MSG(int64_t(cells.x) * cells.y <= kMaxScatterTableTexels &&
                     std::max(cells.x, cells.y) <= kMaxScatterTableSide,
                 "bakeScatterTable where scatterTableFits is false");
    table.originCell.push_back(origin);
    table.cells.push_back(cells);
    table.size = glm::max(table.size, cells);
  }
  const int n = ids::kScatterBlockCells;
  table.blockSize = (table.size + n - 1) / n;
  const size_t layerTexels = size_t(table.size.x) * table.size.y;
  const size_t layerBlocks = size_t(table.blockSize.x) * table.blockSize.y;
  table.texels.assign(layerTexels * 4 * terrain.scatter.size(), 0.0f);
  table.blockTops.assign(layerBlocks * terrain.scatter.size(), kNoTreeTop);
  for (size_t L = 0; L < terrain.scatter.size(); ++L) {
    const ScatterLayerDesc& l = terrain.scatter[L];
    if (l.density <= 0.0) continue;
    float* layer = table.texels.data() + layerTexels * 4 * L;
    float* tops = table.blockTops.data() + layerBlocks * L;
    for (int b = 0; b < table.cells[L].y; ++b)
      for (int a = 0; a < table.cells[L].x; ++a) {
        const glm::ivec2 cell = table.originCell[L] + glm::ivec2(a, b);
        const std::optional<glm::dvec4> foot =
            treeFootInCell(l, hf, frame, terrain.waterLevelMetres, cell.x, cell.y);
        if (!foot) continue;
        float* texel = layer + (size_t(b) * table.size.x + a) * 4;
        texel[0] = float(foot->x);
        texel[1] = float(foot->y);
        texel[2] = float(foot->z - frame.lo);
        texel[3] = float(foot->w);
        // A crown reaches its tree's height over its foot (a cone's apex, an ellipsoid's
        // top just under it), and a trunk stands inside it.
        float& top = tops[size_t(b / n) * table.blockSize.x + a / n];
        top = std::max(top, texel[2] + float(l.heightMetres) * texel[3]);
      }
  }
  return table;
}

TreeRayHit intersectTreesReference(const TerrainDesc& terrain, const Heightfield& hf,
                                   const TerrainFrame& frame, const glm::dvec3& o,
                                   const glm::dvec3& d, double tMax) {
  TreeRayHit best;
  double tBest = std::min(tMax, terrain.scatterDistanceMetres);
  for (size_t L = 0; L < terrain.scatter.size(); ++L) {
    const ScatterLayerDesc& layer = terrain.scatter[L];
    if (layer.density <= 0.0) continue;
    const double s = layer.spacingMetres;
    const glm::dvec2 p(o.x / s, o.z / s), dir(d.x / s, d.z / s);
    int i = int(std::floor(p.x)), j = int(std::floor(p.y));
    const int stepI = dir.x >= 0.0 ? 1 : -1, stepJ = dir.y >= 0.0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    double nextI = dir.x != 0.0 ? (i + (dir.x > 0.0 ? 1 : 0) - p.x) / dir.x : inf;
    double nextJ = dir.y != 0.0 ? (j + (dir.y > 0.0 ? 1 : 0) - p.y) / dir.y : inf;
    const double deltaI = dir.x != 0.0 ? std::abs(1.0 / dir.x) : inf;
    const double deltaJ = dir.y != 0.0 ? std::abs(1.0 / dir.y) : inf;
    for (;;) {
      if (auto crown = treeInCell(layer, hf, frame, terrain.waterLevelMetres, i, j)) {
        const double te = scatter::treeEntry(int(layer.kind), o, d, crown->centre, crown->radii);
        if (te >= 0.0 && te < tBest) {
          tBest = te;
          best = {true, te, int(L), *crown};
        }
      }
      const double tExit = std::min(nextI, nextJ);
      if (tExit >= tBest) break;  // crowns stay within their cells
      if (nextI < nextJ) {
        nextI += deltaI;
        i += stepI;
      } else {
        nextJ += deltaJ;
        j += stepJ;
      }
    }
  }
  return best;
}

}  // namespace terra
