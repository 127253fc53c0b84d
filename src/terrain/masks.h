// The masks terrain tools compute from a heightmap's shape, baked once per map for the
// materials (shaders/lighting/terrain_shading.glsl): curvature, which tells gullies and
// the feet of cliffs (concave) from ridges (convex), and flow accumulation by the D8
// rule (O'Callaghan & Mark 1984): how much of the map drains through each sample, which
// finds valleys and wet gullies. And the sky's visibility for the terrain's ambient
// occlusion (shaders/lighting/ao.glsl), horizon-based after Bavoil & Sainz's HBAO on the
// heightfield: baked here at every sample, a frame reads one filtered value where it
// evaluated twelve heights per pixel.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "terrain/heightfield.h"

namespace terra {

struct TerrainMasks {
  int width = 0, height = 0;  // as the heightfield's samples
  // Per sample: x = curvature, the change of slope across one sample, metres per metre
  // (the Laplacian times the spacing; positive where concave); y = flow, log2(1 +
  // samples that drain through it) / log2(1 + all samples), in [0, 1], widened by a 5x5
  // maximum so that a channel survives the footprint's averaging; z = sky visibility in
  // [0, 1] (skyVisibilityAt).
  std::vector<glm::vec3> values;
};

TerrainMasks bakeTerrainMasks(const Heightfield& hf, const TerrainFrame& frame);

// The horizon-based sky visibility at world (x, z) on the surface: 1 less the mean, over
// 6 directions, of the sine of the highest terrain elevation seen at 3 and 12 cells
// (the shorter cell side), heights clamped to the map's edge.
double skyVisibilityAt(const Heightfield& hf, const TerrainFrame& frame, double x, double z);

// The same through the disk cache (core/atomic_file.h cacheDirectory), keyed by the map's
// content hash and the frame's cell size and height mapping: the bake takes about 0.2 s
// for 1025^2 samples, a read a few milliseconds. fromCache, if given, says which.
TerrainMasks loadOrBakeTerrainMasks(const Heightfield& hf, const TerrainFrame& frame,
                                    bool* fromCache = nullptr);

}  // namespace terra
