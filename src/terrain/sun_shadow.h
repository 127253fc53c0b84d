// The sun's shadow on the terrain as a height map: for every sample, the lowest height
// at which a point above it still sees the sun past the heightfield,
//   L(x) = max over s >= 0 of h(x + s u) - s tan(elevation),
// with u the sun's horizontal direction. A point (x, y) is lit by the terrain iff
// y >= L(x), so one lookup replaces a shadow ray for every point over the map, on the
// ground, on objects or under water. It is baked in one sweep towards the sun, column
// by column along the direction's dominant axis: each sample takes the larger of its own
// height and the previous column's L, interpolated linearly at where the sun's line
// crosses it, less the drop over that step (the line-sweep formulation of horizon maps,
// as in Timonen & Westerholm 2010, "Scalable Height Field Self-Shadowing", for one light
// direction). O(N^2) for N^2 samples: a few milliseconds for 1025^2, rebaked when the
// sun moves. The interpolation blurs L by a fraction of a sample per column; the
// shader's exact shadow ray (sun.terrain_shadows = "ray") is the measured reference
// (tests/test_sun_shadow.cpp, docs/benchmarks.md).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "terrain/heightfield.h"

namespace terra {

struct SunShadowMap {
  int width = 0, height = 0;  // as the heightfield's samples
  // Per sample: L in the heightfield's own units (v, as Heightfield::values; world
  // metres by TerrainFrame::worldHeight). 3e38 where nothing over the sample is lit.
  std::vector<float> values;
};

// toSun: unit direction towards the sun, world axes (y up); any elevation, below the
// horizon included.
SunShadowMap bakeSunShadowMap(const Heightfield& hf, const TerrainFrame& frame,
                              const glm::dvec3& toSun);

// Bilinear L at world (x, z) in metres (clamped to the map); the shader's lookup.
double sunShadowHeight(const SunShadowMap& map, const TerrainFrame& frame, double x, double z);

}  // namespace terra
