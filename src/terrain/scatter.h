// C++ (double precision) instance of shaders/terrain/scatter.glsl, where the vegetation of
// terrain.scatter stands, and the exact reference for rays against it: the same cells
// walked as shaders/terrain/trees.glsl walks them, from the ray's start, each tree's crown
// (a quadric) and trunk (a cylinder) solved in double.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

namespace scatter {
using real = double;
using uint = uint32_t;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using vec4 = glm::dvec4;
using glm::abs;
using glm::clamp;
using glm::dot;
using glm::max;
using glm::min;
using glm::sqrt;

#define TM_FN inline
#include "../../shaders/common/hash.glsl"
#include "../../shaders/terrain/scatter.glsl"
#undef TM_FN
}  // namespace scatter

struct TreeCrown {
  glm::dvec3 centre, radii;  // world metres
};

// The tree of cell (i, j) of a layer (cells of layer.spacingMetres, world-aligned), or
// none: no tree drawn there, off the map, under waterLevel or on unsuitable ground.
// x, y = its foot within the cell, in cells from the cell's low corner (scatterCellTree's
// x, z); z = the ground's height there, world metres; w = its size factor.
std::optional<glm::dvec4> treeFootInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                         const TerrainFrame& frame,
                                         std::optional<double> waterLevel, int i, int j);
// Its crown, or none.
std::optional<TreeCrown> treeInCell(const ScatterLayerDesc& layer, const Heightfield& hf,
                                    const TerrainFrame& frame, std::optional<double> waterLevel,
                                    int i, int j);

// Every cell's tree, for each layer, over the cells that can hold one (those under the
// map), baked once a terrain and its layers: what shaders/terrain/trees.glsl reads for a
// cell with HAS_SCATTER_TABLE instead of drawing its tree and finding its ground again at
// every step of every walk. Each texel is treeFootInCell's, the height over the frame's
// lowest (frame.lo), and a size of 0 where the cell has no tree.
struct ScatterTable {
  glm::ivec2 size{0};                  // texels of each layer: the largest layer's cells
  std::vector<glm::ivec2> originCell;  // per layer: the world cell of its texel (0, 0)
  std::vector<glm::ivec2> cells;       // per layer: the cells it holds along x and z
  std::vector<float> texels;           // RGBA, layer after layer, size.x * size.y each
  // Per kScatterBlockCells-square block of texels, layer after layer (blockSize each):
  // the highest tree top in it, metres over frame.lo, or kNoTreeTop. A walk skips a
  // block that the ray passes over.
  glm::ivec2 blockSize{0};
  std::vector<float> blockTops;
};
inline constexpr float kNoTreeTop = -1e30f;
// At most this many texels a layer (64 MiB of RGBA32F): a map of more cells walks its
// trees as it draws them (terrain.scatter over a large map at a small spacing).
inline constexpr int64_t kMaxScatterTableTexels = int64_t(2048) * 2048;
inline constexpr int kMaxScatterTableSide = 16384;  // GL 4.5's least GL_MAX_TEXTURE_SIZE
// The cells of layer's grid that hold the map, from its world cell origin (out).
glm::ivec2 scatterTableCells(const ScatterLayerDesc& layer, const TerrainFrame& frame,
                             const Heightfield& hf, glm::ivec2* origin = nullptr);
// Whether every layer's table fits kMaxScatterTableTexels, from the scene alone (terrain.size
// and the spacings, with a cell to spare at each side), so that the program can be chosen
// before the terrain loads.
bool scatterTableFits(const TerrainDesc& terrain);
ScatterTable bakeScatterTable(const TerrainDesc& terrain, const Heightfield& hf,
                              const TerrainFrame& frame);

struct TreeRayHit {
  bool hit = false;
  double t = 0.0;  // metres along the (unit) direction
  int layer = -1;
  TreeCrown crown;
};

// The nearest tree (crown or trunk) of the terrain's layers on the ray with t in [0, tMax].
TreeRayHit intersectTreesReference(const TerrainDesc& terrain, const Heightfield& hf,
                                   const TerrainFrame& frame, const glm::dvec3& origin,
                                   const glm::dvec3& dir, double tMax);

}  // namespace terra
