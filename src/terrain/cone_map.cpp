#include "terrain/cone_map.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/progress.h"
#include "terrain/max_mip.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

constexpr uint32_t kConeMagic = 0x4d434e54;  // "TNCM"
constexpr uint32_t kConeVersion = 1;
constexpr uint32_t kRelaxedVersion = 1;  // its own file name; the header holds kConeVersion

struct Candidate {
  double bound;  // a lower bound of the squared ratio to every cell under the node
  int level, x, z;
};

// The bake's cap on node expansions per cell, per level of the pyramid, which makes the
// bake O(N^2 log N) on any map. Uncapped, the alpine maps need 67, 84 and 105 a cell on
// average at 1024^2, 2048^2 and 4096^2 cells (about 6 to 7 a level); at 16 a level about
// 1.4% of the 1024^2 cells reach the cap, and their ratios keep 95% or more of the exact.
constexpr int kExpansionsPerLevel = 16;

// Runs the rows [0, rows) over threads (0: every hardware thread), each thread with
// its own worker from makeWorker() (a callable taking the row, holding that thread's
// scratch state); rowDone, if given, is called after each row, one call at a time.
template <typename MakeWorker>
void forEachRowInParallel(int rows, int threads, const std::function<void()>& rowDone,
                          MakeWorker makeWorker) {
  const int nThreads =
      threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<int> nextRow{0};
  std::mutex progressMutex;
  std::vector<std::thread> pool;
  for (int i = 0; i < nThreads; ++i)
    pool.emplace_back([&] {
      auto worker = makeWorker();
      for (int row; (row = nextRow.fetch_add(1)) < rows;) {
        worker(row);
        if (rowDone) {
          std::lock_guard<std::mutex> lock(progressMutex);
          rowDone();
        }
      }
    });
  for (auto& th : pool) th.join();
}

}  // namespace

ConeMap bakeConeMap(const Heightfield& hf, int threads, const std::function<void()>& rowDone,
                    int expansionsPerCell) {
  const int nx = hf.cellsX(), nz = hf.cellsZ();
  ConeMap cm;
  cm.width = nx;
  cm.height = nz;
  cm.data.resize(size_t(nx) * nz * 2);

  // The march's own max pyramid (terrain/max_mip.h): level 0 holds each cell's highest
  // corner. Its padding nodes hold MaxMip::kEmpty, below any apex, so the search below
  // never offers them.
  const MaxMip pyr = buildMaxMip(hf);
  const MaxMip::Level& cellMax = pyr.levels[0];
  std::vector<float> apex(size_t(nx) * nz);
  for (int z = 0; z < nz; ++z)
    for (int x = 0; x < nx; ++x) {
      float m = -INFINITY;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          int sx = x + dx, sz = z + dz;
          if (sx >= 0 && sx < nx && sz >= 0 && sz < nz) m = std::max(m, cellMax.at(sx, sz));
        }
      apex[size_t(z) * nx + x] = m;
    }
  const int top = int(pyr.levels.size()) - 1;

  // A node's bound: no cell under it is higher than its maximum m, nor nearer C than the
  // gap to its footprint, so gap / (m - apex) bounds the ratio to every cell under it
  // from below (and is that cell's exact term for a leaf). The search orders squared
  // bounds, which saves a square root per node.
  constexpr double kNone = double(ConeMap::kMaxRatio) * double(ConeMap::kMaxRatio);
  auto boundOf = [&](int cx, int cz, float hb, int level, int x, int z) {
    const float m = pyr.levels[size_t(level)].at(x, z);
    if (m <= hb) return kNone;
    // Node footprint in cells: [x0, x1) x [z0, z1). Cell C is [cx, cx+1) x [cz, cz+1).
    const int x0 = x << level, z0 = z << level;
    const int x1 = std::min((x + 1) << level, nx), z1 = std::min((z + 1) << level, nz);
    const double gx = std::max({0, x0 - (cx + 1), cx - x1});
    const double gz = std::max({0, z0 - (cz + 1), cz - z1});
    const double rise = double(m - hb);
    return (gx * gx + gz * gz) / (rise * rise);
  };
  const int cap =
      expansionsPerCell > 0 ? expansionsPerCell : kExpansionsPerLevel * std::max(top, 1);

  struct Search {
    double best;     // the least squared ratio found, or a conservative bound of it
    int argX, argZ;  // the leaf that gave best, or -1
  };
  // The children of node c that exist (a level narrower than two along an axis has one).
  auto forEachChild = [&](const Candidate& c, auto&& visit) {
    const int cl = c.level - 1;
    const MaxMip::Level& below = pyr.levels[size_t(cl)];
    for (int dz = 0; dz < 2; ++dz)
      for (int dx = 0; dx < 2; ++dx) {
        const int kx = 2 * c.x + dx, kz = 2 * c.z + dz;
        if (kx < below.width && kz < below.height) visit(cl, kx, kz);
      }
  };
  // Greatest bound first: a stack's top and a heap's front are then the least.
  const auto boundAbove = [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; };
  // Depth first, the child of least bound first, pruning by the best leaf so far: the
  // fastest way to the exact minimum. Returns false if it needed more than cap expansions.
  auto depthFirst = [&](int cx, int cz, float hb, Search& s, std::vector<Candidate>& stack) {
    stack.clear();
    auto offer = [&](int level, int x, int z) {
      const double b = boundOf(cx, cz, hb, level, x, z);
      if (b < s.best) stack.push_back({b, level, x, z});
    };
    offer(top, 0, 0);
    for (int expanded = 0; !stack.empty();) {
      const Candidate c = stack.back();
      stack.pop_back();
      if (c.bound >= s.best) continue;  // the best has tightened since it was offered
      if (c.level == 0) {
        s = {c.bound, c.x, c.z};
        continue;
      }
      if (++expanded > cap) return false;
      const size_t first = stack.size();
      forEachChild(c, offer);
      std::sort(stack.begin() + long(first), stack.end(), boundAbove);
    }
    return true;
  };
  // Best first: the candidate of least bound is expanded next, so the first leaf off the
  // heap is the exact minimum, and a search cut off after cap expansions still holds a
  // tight lower bound of it, the least bound on the heap (every cell not yet ruled out
  // lies under one of its candidates). Slower than depth first by its heap.
  auto bestFirst = [&](int cx, int cz, float hb, Search& s, std::vector<Candidate>& heap) {
    heap.clear();
    auto offer = [&](int level, int x, int z) {
      const double b = boundOf(cx, cz, hb, level, x, z);
      if (b >= s.best) return;
      heap.push_back({b, level, x, z});
      std::push_heap(heap.begin(), heap.end(), boundAbove);
    };
    offer(top, 0, 0);
    for (int expanded = 0; !heap.empty(); ++expanded) {
      std::pop_heap(heap.begin(), heap.end(), boundAbove);
      const Candidate c = heap.back();
      heap.pop_back();
      if (c.level == 0 || expanded == cap) {
        s = {c.bound, c.level == 0 ? c.x : -1, c.z};
        return;
      }
      forEachChild(c, offer);
    }
  };

  auto bakeRow = [&](int cz, std::vector<Candidate>& scratch) {
    // The cell that bounded the previous cell usually nearly bounds this one: its exact
    // ratio here is a valid upper bound (it is one of the terms of the minimum), and
    // starting from it prunes most of the tree before the search begins.
    int seedX = -1, seedZ = -1;
    for (int cx = 0; cx < nx; ++cx) {
      const float hb = apex[size_t(cz) * nx + cx];
      const double seeded = seedX >= 0 ? boundOf(cx, cz, hb, 0, seedX, seedZ) : kNone;
      const Search start{seeded, seeded < kNone ? seedX : -1, seedZ};
      Search s = start;
      if (!depthFirst(cx, cz, hb, s, scratch)) {
        s = start;
        bestFirst(cx, cz, hb, s, scratch);
      }
      seedX = s.argX;
      seedZ = s.argZ;
      // Round down so that the float stored is never larger than the exact bound.
      const double best = std::sqrt(s.best);
      float r = float(best);
      if (double(r) > best) r = std::nextafter(r, 0.0f);
      cm.data[(size_t(cz) * nx + cx) * 2] = r;
      cm.data[(size_t(cz) * nx + cx) * 2 + 1] = hb;
    }
  };

  forEachRowInParallel(nz, threads, rowDone, [&] {
    std::vector<Candidate> scratch;
    scratch.reserve(1024);
    return [&bakeRow, scratch](int row) mutable { bakeRow(row, scratch); };
  });
  return cm;
}

namespace {

// The bake's probe of one direction from a cell's centre: the bilinear surface every
// half cell out to kNearCells, then every eighth of the distance, so that a ray of 1024
// cells costs about 45 probes. Point probes, as the literature's texel probes: bounds
// from the max and min pyramids instead made every far probe look like a second
// crossing (a node's range straddles any slope), and the cones no wider than the
// conservative ones (the default scene: 0 holes, but 17 steps a ray against cone's 11).
constexpr int kRelaxedDirections = 16;
constexpr double kNearCells = 4.0;

}  // namespace

ConeMap bakeRelaxedConeMap(const Heightfield& hf, int threads,
                           const std::function<void()>& rowDone) {
  const int nx = hf.cellsX(), nz = hf.cellsZ();
  ConeMap cm;
  cm.width = nx;
  cm.height = nz;
  cm.data.resize(size_t(nx) * nz * 2);
  float globalMax = -INFINITY;
  for (float v : hf.values) globalMax = std::max(globalMax, v);
  double dirX[kRelaxedDirections], dirZ[kRelaxedDirections];
  for (int k = 0; k < kRelaxedDirections; ++k) {
    const double angle = (k + 0.5) * 2.0 * 3.14159265358979323846 / kRelaxedDirections;
    dirX[k] = std::cos(angle);
    dirZ[k] = std::sin(angle);
  }

  auto bakeCell = [&](int cx, int cz) {
    const double x0 = cx + 0.5, z0 = cz + 0.5;
    const double apex = 0.25 * (double(hf.at(cx, cz)) + hf.at(cx + 1, cz) + hf.at(cx, cz + 1) +
                                hf.at(cx + 1, cz + 1));
    double best = ConeMap::kMaxRatio;
    for (int k = 0; k < kRelaxedDirections; ++k) {
      // Slopes g = (h - apex) / distance seen from the apex. A ray towards the apex along
      // slope s is inside the surface where it passes below it; it crosses the surface
      // twice before the apex exactly when some point nearer the apex is above the ray
      // (g < s there) and some farther one below it (g > s). So the slopes that must stay
      // out of the cone are those below the largest g that exceeds the least g nearer.
      double nearestMin = INFINITY, nearestRho = 1.0;  // least g nearer the apex, and where
      for (double rho = 0.5;;) {
        const double px = x0 + dirX[k] * rho, pz = z0 + dirZ[k] * rho;
        if (px < 0.0 || pz < 0.0 || px > nx || pz > nz) break;
        const double h = gridHeight(hf, px, pz);
        const double g = (h - apex) / rho;
        // A margin for the heights' float rounding (half an ulp each, over the distance of
        // either slope): on a plane every g is the same slope.
        const double margin =
            1.2e-7 * (std::abs(h) + std::abs(apex)) * (1.0 / rho + 1.0 / nearestRho);
        if (h > apex && g > nearestMin + margin) best = std::min(best, 1.0 / g);
        if (g < nearestMin) {
          nearestMin = g;
          nearestRho = rho;
        }
        const double stepCells = rho < kNearCells ? 0.5 : rho / 8.0;
        // Nothing farther can tighten the ratio: even the map's highest point would
        // stand at a shallower slope.
        if (globalMax <= apex || (rho + stepCells) / (globalMax - apex) >= best) break;
        rho += stepCells;
      }
    }
    cm.data[(size_t(cz) * nx + cx) * 2] = float(best);
    cm.data[(size_t(cz) * nx + cx) * 2 + 1] = float(apex);
  };

  forEachRowInParallel(nz, threads, rowDone, [&] {
    return [&](int row) {
      for (int cx = 0; cx < nx; ++cx) bakeCell(cx, row);
    };
  });
  return cm;
}

static bool readCache(const std::string& path, const Heightfield& hf, ConeMap& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  uint32_t header[4];
  uint64_t hash = 0;
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return false;
  if (!in.read(reinterpret_cast<char*>(&hash), sizeof hash)) return false;
  if (header[0] != kConeMagic || header[1] != kConeVersion || int(header[2]) != hf.cellsX() ||
      int(header[3]) != hf.cellsZ() || hash != hf.contentHash)
    return false;
  out.width = hf.cellsX();
  out.height = hf.cellsZ();
  out.data.resize(size_t(out.width) * out.height * 2);
  return bool(in.read(reinterpret_cast<char*>(out.data.data()),
                      std::streamsize(out.data.size() * sizeof(float))));
}

static void writeCache(const std::string& path, const Heightfield& hf, const ConeMap& cm) {
  const uint32_t header[4] = {kConeMagic, kConeVersion, uint32_t(cm.width), uint32_t(cm.height)};
  const size_t dataBytes = cm.data.size() * sizeof(float);
  std::vector<char> bytes(sizeof header + sizeof hf.contentHash + dataBytes);
  std::memcpy(bytes.data(), header, sizeof header);
  std::memcpy(bytes.data() + sizeof header, &hf.contentHash, sizeof hf.contentHash);
  std::memcpy(bytes.data() + sizeof header + sizeof hf.contentHash, cm.data.data(), dataBytes);
  writeCacheFile(path, bytes.data(), bytes.size());
}

static std::string coneCachePath(const Heightfield& hf, ConeKind kind) {
  const bool relaxed = kind == ConeKind::Relaxed;
  return (fs::path(cacheDirectory()) / ((relaxed ? "relaxed-cones-v" : "cones-v") +
                                        std::to_string(relaxed ? kRelaxedVersion : kConeVersion) +
                                        "-" + hex64(hf.contentHash) + ".bin"))
      .string();
}

std::optional<ConeMapLoad> loadCachedConeMap(const Heightfield& hf, ConeKind kind) {
  ConeMapLoad r;
  r.cachePath = coneCachePath(hf, kind);
  if (!readCache(r.cachePath, hf, r.map)) return std::nullopt;
  r.fromCache = true;
  return r;
}

ConeMapLoad loadOrBakeConeMap(const Heightfield& hf, ConeKind kind) {
  if (std::optional<ConeMapLoad> cached = loadCachedConeMap(hf, kind)) return std::move(*cached);
  ConeMapLoad r;
  const bool relaxed = kind == ConeKind::Relaxed;
  r.cachePath = coneCachePath(hf, kind);
  auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar(relaxed ? "baking the relaxed cone map" : "baking the cone map", hf.cellsZ(),
                  stderrIsTerminal());
  r.map = relaxed ? bakeRelaxedConeMap(hf, 0, [&] { bar.advance(); })
                  : bakeConeMap(hf, 0, [&] { bar.advance(); });
  bar.finish();
  r.bakeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeCache(r.cachePath, hf, r.map);
  return r;
}

}  // namespace terra
