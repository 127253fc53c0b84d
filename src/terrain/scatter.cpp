#include "terrain/scatter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "terrain/surface.h"

namespace terra {

std::optional<TreeCrown> treeInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                    const TerrainFrame& frame, std::optional<double> waterLevel,
                                    int i, int j) {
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
  const glm::dvec3 crown =
      scatter::scatterCrown(int(layer.kind), layer.heightMetres * tree.y, width * tree.y);
  return TreeCrown{{x, ground + crown.x, z}, {crown.y, crown.z, crown.y}};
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
