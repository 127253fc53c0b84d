// A heightmap and where it sits in the world. Samples sit on a regular grid; the
// surface between them is the bilinear patch of shaders/terrain/surface.glsl.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace terra {

struct Heightfield {
  int width = 0;              // samples along x
  int height = 0;             // samples along z
  std::vector<float> values;  // sample values v; world height = lo + v * (hi - lo)
  std::string source;         // file it came from, or a description
  uint64_t contentHash = 0;   // of dimensions and values; keys the cone-map cache
  // A DEM (terrain/dem.h): values are elevations in metres, and spacingMetres (0 when
  // unknown) the georeferenced distance between samples along x and z. Scenes that do
  // not give terrain.height_range and terrain.size take these.
  bool heightsInMetres = false;
  glm::dvec2 spacingMetres{0.0};
  long noDataFilled = 0;  // a DEM's no-data (or NaN) samples filled at load

  float at(int x, int z) const { return values[size_t(z) * width + x]; }
  int cellsX() const { return width - 1; }
  int cellsZ() const { return height - 1; }
  void rehash();
};

// A DEM that GDAL reads (terrain/dem.h isDemFile) is read by loadDem. Otherwise:
// reads channel 0 of any image OIIO can read. Integer formats map to [0,1]
// (value / max of the type); float formats keep their raw values. Throws InputError
// naming the file if it is missing, corrupt, too small (< 2x2) or not finite.
// A raw heightmap (isRawHeightmap) is read by raw's layout instead: 16-bit samples map
// to [0, 1] as value / 65535, 32-bit floats are kept; without a size the map must be
// square (2^n + 1 included), and a file whose size matches no layout is refused.
Heightfield loadHeightfield(const std::string& path, const RawLayout& raw = {});
// .r16, .raw (16-bit) and .r32 (float), whatever the case.
bool isRawHeightmap(const std::string& path);
Heightfield makeFlatHeightfield(int width, int height, float value);

// Every GL 4.5 implementation takes textures of this many texels a side
// (GL_MAX_TEXTURE_SIZE is at least 16384), so a map this size needs no query.
inline constexpr int kMaxHeightmapSamples = 16384;

// The same surface on a coarser grid of at most maxSamples a side: samples of the
// bilinear surface at evenly spaced points, corners kept, so the map keeps its extent.
// Returns hf itself when it fits.
Heightfield resampleToFit(const Heightfield& hf, int maxSamples);
// The same surface on a grid of width x height samples (each at least 2), corners kept.
// Not OpenImageIO's resample: it aligns pixel centres, (x + 0.5) * scale, but a map's
// samples are the grid's corners, and the map must keep its extent.
Heightfield resampleHeightfield(const Heightfield& hf, int width, int height);
// The width x height samples from (x0, z0); the spacing is kept, so the extent shrinks.
Heightfield cropHeightfield(const Heightfield& hf, int x0, int z0, int width, int height);

// World placement of a heightfield: sample (i, j) sits at
// (minCorner.x + i * cell.x, lo + v * heightScale, minCorner.y + j * cell.y).
struct TerrainFrame {
  glm::dvec2 minCorner{0.0};            // metres, world x,z of sample (0,0)
  glm::dvec2 cellMetres{1.0};           // metres, grid spacing along x and z
  double lo = 0.0;                      // metres, height of v = 0
  double heightScale = 1.0;             // metres per unit of v
  glm::dvec3 boxMin{0.0}, boxMax{0.0};  // metres, bounds of the whole surface
  // Beyond the map: nothing, or (skirt) an apron, the plane y = boxMin.y outside the
  // map's x,z rectangle.
  TerrainEdge edge = TerrainEdge::Void;

  static TerrainFrame from(const TerrainDesc& desc, const Heightfield& hf);
  double worldHeight(float v) const { return lo + double(v) * heightScale; }
};

// Height of the bilinear surface at world (x, z), in metres; clamps to the edge.
double surfaceHeight(const Heightfield& hf, const TerrainFrame& frame, double x, double z);
// The same in the grid's own units: at (gx, gz) cells from sample (0, 0), in sample
// values v; clamps to the edge.
double gridHeight(const Heightfield& hf, double gx, double gz);

// The surface's slope at every sample, for smooth shading normals (the shading samples
// it bicubically and by footprint; shaders/terrain/heightfield.glsl): (dh/dx, dh/dz) in
// metres per metre, central differences of the samples (one-sided at the borders), which
// is the mean of the gradients of the patches that meet there. Clamped to
// +-kMaxShadingSlope so that a half-float texture holds it.
inline constexpr float kMaxShadingSlope = 6.0e4f;
std::vector<glm::vec2> sampleSlopes(const Heightfield& hf, const TerrainFrame& frame);

}  // namespace terra
