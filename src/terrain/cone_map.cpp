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

namespace fs = std::filesystem;

namespace terra {

namespace {

constexpr uint32_t kConeMagic = 0x4d434e54;  // "TNCM"
constexpr uint32_t kConeVersion = 1;
constexpr uint32_t kRelaxedVersion = 1;  // its own file name; the header holds kConeVersion

struct MaxPyramid {
  std::vector<int> w, h;
  std::vector<std::vector<float>> levels;
  float at(int l, int x, int z) const { return levels[size_t(l)][size_t(z) * w[size_t(l)] + x]; }
};

MaxPyramid buildPyramid(std::vector<float> base, int w, int h) {
  MaxPyramid p;
  p.w.push_back(w);
  p.h.push_back(h);
  p.levels.push_back(std::move(base));
  while (p.w.back() > 1 || p.h.back() > 1) {
    const int pw = p.w.back(), ph = p.h.back();
    const int nw = (pw + 1) / 2, nh = (ph + 1) / 2;
    std::vector<float> next(size_t(nw) * nh);
    const auto& prev = p.levels.back();
    for (int z = 0; z < nh; ++z)
      for (int x = 0; x < nw; ++x) {
        float m = -INFINITY;
        for (int dz = 0; dz < 2; ++dz)
          for (int dx = 0; dx < 2; ++dx) {
            int sx = 2 * x + dx, sz = 2 * z + dz;
            if (sx < pw && sz < ph) m = std::max(m, prev[size_t(sz) * pw + sx]);
          }
        next[size_t(z) * nw + x] = m;
      }
    p.w.push_back(nw);
    p.h.push_back(nh);
    p.levels.push_back(std::move(next));
  }
  return p;
}

struct Node {
  int level, x, z;
};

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

ConeMap bakeConeMap(const Heightfield& hf, int threads, const std::function<void()>& rowDone) {
  const int nx = hf.cellsX(), nz = hf.cellsZ();
  ConeMap cm;
  cm.width = nx;
  cm.height = nz;
  cm.data.resize(size_t(nx) * nz * 2);

  std::vector<float> cellMax(size_t(nx) * nz);
  for (int z = 0; z < nz; ++z)
    for (int x = 0; x < nx; ++x)
      cellMax[size_t(z) * nx + x] =
          std::max({hf.at(x, z), hf.at(x + 1, z), hf.at(x, z + 1), hf.at(x + 1, z + 1)});
  std::vector<float> apex(cellMax.size());
  for (int z = 0; z < nz; ++z)
    for (int x = 0; x < nx; ++x) {
      float m = -INFINITY;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          int sx = x + dx, sz = z + dz;
          if (sx >= 0 && sx < nx && sz >= 0 && sz < nz)
            m = std::max(m, cellMax[size_t(sz) * nx + sx]);
        }
      apex[size_t(z) * nx + x] = m;
    }
  const MaxPyramid pyr = buildPyramid(cellMax, nx, nz);
  const int top = int(pyr.levels.size()) - 1;

  auto ratioTo = [&](int cx, int cz, float hb, int dx, int dz) {
    const float m = cellMax[size_t(dz) * nx + dx];
    if (m <= hb) return double(ConeMap::kMaxRatio);
    const double gx = std::max({0, dx - (cx + 1), cx - (dx + 1)});
    const double gz = std::max({0, dz - (cz + 1), cz - (dz + 1)});
    return std::sqrt(gx * gx + gz * gz) / double(m - hb);
  };

  auto bakeRow = [&](int cz, std::vector<Node>& stack) {
    // The cell that bounded the previous cell usually nearly bounds this one: its exact
    // ratio here is a valid upper bound (it is one of the terms of the minimum), and
    // starting from it lets the search prune from the first node.
    int seedX = -1, seedZ = -1;
    for (int cx = 0; cx < nx; ++cx) {
      const float hb = apex[size_t(cz) * nx + cx];
      double best = ConeMap::kMaxRatio;
      int argX = -1, argZ = -1;
      if (seedX >= 0) {
        best = ratioTo(cx, cz, hb, seedX, seedZ);
        if (best < ConeMap::kMaxRatio) {
          argX = seedX;
          argZ = seedZ;
        }
      }
      stack.clear();
      stack.push_back({top, 0, 0});
      while (!stack.empty()) {
        Node n = stack.back();
        stack.pop_back();
        const float m = pyr.at(n.level, n.x, n.z);
        if (m <= hb) continue;
        // Node footprint in cells: [x0, x1) x [z0, z1). Cell C is [cx, cx+1) x [cz, cz+1).
        const int x0 = n.x << n.level, z0 = n.z << n.level;
        const int x1 = std::min((n.x + 1) << n.level, nx), z1 = std::min((n.z + 1) << n.level, nz);
        const double gx = std::max({0, x0 - (cx + 1), cx - x1});
        const double gz = std::max({0, z0 - (cz + 1), cz - z1});
        const double gap = std::sqrt(gx * gx + gz * gz);
        const double ratio = gap / double(m - hb);
        if (ratio >= best) continue;
        if (n.level == 0) {
          best = ratio;
          argX = n.x;
          argZ = n.z;
          continue;
        }
        // Children, farthest pushed first so the nearest is examined first and
        // tightens the bound early.
        Node kids[4];
        double gaps[4];
        int count = 0;
        const int cl = n.level - 1;
        for (int dz = 0; dz < 2; ++dz)
          for (int dx = 0; dx < 2; ++dx) {
            int kx = 2 * n.x + dx, kz = 2 * n.z + dz;
            if (kx >= pyr.w[size_t(cl)] || kz >= pyr.h[size_t(cl)]) continue;
            int kx0 = kx << cl, kz0 = kz << cl;
            int kx1 = std::min((kx + 1) << cl, nx), kz1 = std::min((kz + 1) << cl, nz);
            double ax = std::max({0, kx0 - (cx + 1), cx - kx1});
            double az = std::max({0, kz0 - (cz + 1), cz - kz1});
            kids[count] = {cl, kx, kz};
            gaps[count] = ax * ax + az * az;
            ++count;
          }
        for (int i = 0; i < count; ++i)
          for (int j = i + 1; j < count; ++j)
            if (gaps[j] > gaps[i]) {
              std::swap(gaps[i], gaps[j]);
              std::swap(kids[i], kids[j]);
            }
        for (int i = 0; i < count; ++i) stack.push_back(kids[i]);
      }
      seedX = argX;
      seedZ = argZ;
      // Round down so that the float stored is never larger than the exact bound.
      float r = float(best);
      if (double(r) > best) r = std::nextafter(r, 0.0f);
      cm.data[(size_t(cz) * nx + cx) * 2] = r;
      cm.data[(size_t(cz) * nx + cx) * 2 + 1] = hb;
    }
  };

  forEachRowInParallel(nz, threads, rowDone, [&] {
    std::vector<Node> stack;
    stack.reserve(256);
    return [&bakeRow, stack](int row) mutable { bakeRow(row, stack); };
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

ConeMapLoad loadOrBakeConeMap(const Heightfield& hf, ConeKind kind) {
  ConeMapLoad r;
  const bool relaxed = kind == ConeKind::Relaxed;
  r.cachePath =
      (fs::path(cacheDirectory()) / ((relaxed ? "relaxed-cones-v" : "cones-v") +
                                     std::to_string(relaxed ? kRelaxedVersion : kConeVersion) +
                                     "-" + hex64(hf.contentHash) + ".bin"))
          .string();
  if (readCache(r.cachePath, hf, r.map)) {
    r.fromCache = true;
    return r;
  }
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
