// Cone maps for cone stepping over a bilinear heightfield.
//
// Relaxed cone stepping is Policarpo & Oliveira, "Relaxed Cone Stepping for Relief
// Mapping", GPU Gems 3 ch. 18. Classic cone ratios are not safe under bilinear
// interpolation (Bán, Valasek, Bálint & Vad, "Robust Cone Step Mapping", EGSR 2024);
// this baker follows their fixes in spirit: cones are measured between cells as boxes
// (a cell's box is its highest corner, an upper bound of its bilinear patch), the apex
// height is the maximum over the 3x3 block of cells around it (so the step never needs
// a ratio against the neighbours, which touch the cell), and the march always steps at
// least to the next cell border, testing the patch exactly there.
//
// Bake: branch and bound over a max-mip pyramid of cell maxima (in the manner of
// Valasek & Bán, "Quick Cone Map Generation on the GPU", EG 2022 short paper): a node is
// skipped when it is no higher than the apex or when even its nearest point cannot
// tighten the best ratio found so far. Each cell may expand at most a fixed number of
// nodes per level of the pyramid, so a map of N^2 cells costs O(N^2 log N) whatever its
// shape; a cell that needs more gets the least bound left in a best-first search, a
// ratio no larger than the exact one (still conservative, a little narrower).
//
// Per cell (cx, cz), two floats:
//   ratio: the largest c with gap(C, D) >= c * (max(D) - apex(C)) for every cell D,
//          gap in cells (Euclidean distance between the two cells' squares), heights
//          in sample units v. Capped at kMaxRatio.
//   apex:  max over the 3x3 cells around C of each cell's highest corner, in units v.
// Safety: a point above cell C at height y > apex can move horizontally by up to
// ratio * (y - apex) cells without meeting the surface.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "terrain/heightfield.h"

namespace terra {

struct ConeMap {
  static constexpr float kMaxRatio = 1e9f;
  int width = 0;            // cells along x (heightfield width - 1)
  int height = 0;           // cells along z
  std::vector<float> data;  // interleaved (ratio, apex) per cell, row-major

  float ratio(int cx, int cz) const { return data[(size_t(cz) * width + cx) * 2]; }
  float apex(int cx, int cz) const { return data[(size_t(cz) * width + cx) * 2 + 1]; }
};

// threads <= 0 uses every hardware thread. rowDone, if given, is called (from the
// worker threads, one at a time) after each row of cells. expansionsPerCell caps each
// cell's search (<= 0: the default, 16 per level of the pyramid).
ConeMap bakeConeMap(const Heightfield& hf, int threads = 0,
                    const std::function<void()>& rowDone = {}, int expansionsPerCell = 0);

// Relaxed cones (Policarpo & Oliveira; the relaxed idea after Dummer 2006), per cell:
//   apex:  the surface's height at the cell's centre (the mean of its corners), units v.
//   ratio: the widest cone about the apex such that a ray inside it, heading for the
//          apex, crosses the surface at most once before it: a ray that is still above
//          the surface after a step to the cone's side has crossed nothing, and one that
//          is below has crossed once, in that step. In 16 directions the bilinear
//          surface is probed every half cell out to 4 cells, then every eighth of the
//          distance: the ratio is the least over directions of 1 / g for every slope
//          g = (h - apex) / distance that exceeds a slope nearer the apex.
// Not conservative: a ray that is not aimed at the apex, a feature between two probe
// directions, or one thinner than a probe's spacing near the cell can lie inside a
// cone, and a step can then pass through it (enter and leave in one step). The method
// that uses it (METHOD_RELAXED, shaders/terrain/march.glsl) finds the crossing exactly
// or by binary search once a step ends below the surface; what it skips is measured by
// `terramarch accuracy` and tools/accuracy-battery.sh.
ConeMap bakeRelaxedConeMap(const Heightfield& hf, int threads = 0,
                           const std::function<void()>& rowDone = {});

enum class ConeKind { Conservative, Relaxed };

struct ConeMapLoad {
  ConeMap map;
  bool fromCache = false;
  double bakeSeconds = 0.0;  // 0 when it came from the cache
  std::string cachePath;
};

// The cache lives in cacheDirectory() (core/atomic_file.h), keyed by the heightfield's
// content hash and the bake version.
// A bake shows a progress bar on stderr when stderr is a terminal.
ConeMapLoad loadOrBakeConeMap(const Heightfield& hf, ConeKind kind = ConeKind::Conservative);
// The cached map alone: nullopt when the cache holds none for hf (nothing is baked).
std::optional<ConeMapLoad> loadCachedConeMap(const Heightfield& hf,
                                             ConeKind kind = ConeKind::Conservative);

}  // namespace terra
