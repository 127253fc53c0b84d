// The maximum mipmap of a heightfield (Tevs, Ihrke & Seidel, "Maximum Mipmaps for Fast,
// Accurate, and Scalable Dynamic Height Field Rendering", I3D 2008): level 0 holds each
// cell's highest corner, an upper bound of its bilinear patch; each level above holds
// the maximum of the 2x2 nodes below it. A ray skips any node whose box it passes
// above, descends into the others, and solves the leaf cells exactly, so its step count
// grows with log N where a cone march's can grow with N (beside sheer walls).
//
// Levels are padded to powers of two per axis (GL's mip chain halves each dimension
// down to 1); padding nodes hold kEmpty, lower than any height, so they are always
// skipped. Heights are in sample units v, as the heightfield's values. No bake: the
// pyramid is one O(N^2) pass, milliseconds for 1024^2 cells.
#pragma once

#include <vector>

#include "terrain/heightfield.h"

namespace terra {

struct MaxMip {
  static constexpr float kEmpty = -3.0e38f;
  struct Level {
    int width = 0, height = 0;  // nodes along x, z
    std::vector<float> values;  // row-major, highest corner below each node, units v
    float at(int x, int z) const { return values[size_t(z) * width + x]; }
  };
  std::vector<Level> levels;  // levels[0]: one node per cell (padded); the last: 1x1
  int cellsX = 0, cellsZ = 0;
};

MaxMip buildMaxMip(const Heightfield& hf);

// The pyramid's top level (its 1x1 node) for a map of cellsX x cellsZ cells: ceil(log2)
// of the larger count. buildMaxMip builds exactly this many levels above level 0, and
// the shader starts its traversal there.
int maxMipTopLevel(int cellsX, int cellsZ);

}  // namespace terra
