// Droplet and thermal erosion; see erosion.h for the methods and their papers.
#include "terrain/erosion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"

namespace terra {

namespace {

struct BrushTap {
  int dx, dy;
  double weight;  // the taps' weights sum to 1
};

std::vector<BrushTap> discBrush(int radius) {
  std::vector<BrushTap> taps;
  double total = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const double d = std::sqrt(double(dx * dx + dy * dy));
      if (d < radius) {
        taps.push_back({dx, dy, radius - d});
        total += radius - d;
      }
    }
  for (BrushTap& t : taps) t.weight /= total;
  return taps;
}

// Bilinear height (samples of height) at (px, py) inside [0, width-1) x [0, height-1),
// and its gradient (samples of height per sample).
double heightAndGradient(const HeightGrid& g, double toSamples, double px, double py, double& gradX,
                         double& gradY) {
  const int x = int(px), y = int(py);
  const double u = px - x, v = py - y;
  const double a = g.at(x, y), b = g.at(x + 1, y), c = g.at(x, y + 1), d = g.at(x + 1, y + 1);
  gradX = ((b - a) * (1 - v) + (d - c) * v) * toSamples;
  gradY = ((c - a) * (1 - u) + (d - b) * u) * toSamples;
  return (a * (1 - u) * (1 - v) + b * u * (1 - v) + c * (1 - u) * v + d * u * v) * toSamples;
}

}  // namespace

ErosionTally erodeByWater(HeightGrid& grid, const WaterErosionParams& p) {
  TM_CHECK(grid.values.size() == size_t(grid.width) * size_t(grid.height));
  TM_CHECK(p.reliefSamples > 0 && p.brushRadius >= 1);
  ErosionTally tally;
  if (grid.width < 2 || grid.height < 2) return tally;
  const double toSamples = p.reliefSamples, toRange = 1.0 / p.reliefSamples;
  const std::vector<BrushTap> brush = discBrush(p.brushRadius);
  std::mt19937 rng(p.seed * 7919u + 3u);
  std::uniform_real_distribution<double> startX(0.0, double(grid.width - 1));
  std::uniform_real_distribution<double> startY(0.0, double(grid.height - 1));
  for (int drop = 0; drop < p.droplets; ++drop) {
    double px = startX(rng), py = startY(rng), dirX = 0, dirY = 0;
    double speed = 1, water = 1, sediment = 0;
    for (int step = 0; step < p.maxSteps; ++step) {
      const int cx = int(px), cy = int(py);
      const double u = px - cx, v = py - cy;
      double gradX, gradY;
      const double here = heightAndGradient(grid, toSamples, px, py, gradX, gradY);
      dirX = dirX * p.inertia - gradX * (1 - p.inertia);
      dirY = dirY * p.inertia - gradY * (1 - p.inertia);
      const double len = std::sqrt(dirX * dirX + dirY * dirY);
      if (len < 1e-12) break;  // a flat: the droplet stays and dries up
      px += dirX / len;
      py += dirY / len;
      if (px < 0 || py < 0 || px >= grid.width - 1 || py >= grid.height - 1)
        break;  // off the map, with what it carries
      double nextGradX, nextGradY;
      const double rise = heightAndGradient(grid, toSamples, px, py, nextGradX, nextGradY) - here;
      const double capacity = std::max(-rise * speed * water * p.capacityFactor, p.minCapacity);
      if (sediment > capacity || rise > 0) {
        // Fill the pit it climbed out of, or lay down part of the excess, on the four
        // samples around where it was.
        const double amount =
            rise > 0 ? std::min(rise, sediment) : (sediment - capacity) * p.depositRate;
        sediment -= amount;
        tally.deposited += amount;
        const double a = amount * toRange;
        grid.at(cx, cy) += a * (1 - u) * (1 - v);
        grid.at(cx + 1, cy) += a * u * (1 - v);
        grid.at(cx, cy + 1) += a * (1 - u) * v;
        grid.at(cx + 1, cy + 1) += a * u * v;
      } else {
        // Never more than the drop, so that it digs no pit behind it.
        const double amount = std::min((capacity - sediment) * p.erodeRate, -rise);
        for (const BrushTap& t : brush) {
          const int x = cx + t.dx, y = cy + t.dy;
          // The border is the base level that water runs off to, and is not eroded: a
          // droplet that reaches it leaves the map before it could fill the pit its brush
          // dug there, so a border that eroded was carved deeper without limit.
          if (x <= 0 || y <= 0 || x >= grid.width - 1 || y >= grid.height - 1) continue;
          double& h = grid.at(x, y);
          const double take = amount * t.weight * toRange;
          h -= take;
          sediment += take * toSamples;
          tally.eroded += take * toSamples;
        }
      }
      speed = std::sqrt(std::max(speed * speed - rise * p.gravity, 0.0));
      water *= 1 - p.evaporation;
    }
  }
  return tally;
}

void erodeByTalus(HeightGrid& grid, int iterations, double talus, double rate) {
  TM_CHECK(grid.values.size() == size_t(grid.width) * size_t(grid.height));
  const int w = grid.width, hgt = grid.height;
  std::vector<double> delta(grid.values.size());
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (int it = 0; it < iterations; ++it) {
    std::fill(delta.begin(), delta.end(), 0.0);
    for (int y = 1; y < hgt - 1; ++y)
      for (int x = 1; x < w - 1; ++x) {
        const size_t i = size_t(y) * size_t(w) + size_t(x);
        for (int k = 0; k < 8; ++k) {
          const size_t j = size_t(y + dy[k]) * size_t(w) + size_t(x + dx[k]);
          const double d = grid.values[i] - grid.values[j];
          const double limit = k < 4 ? talus : talus * 1.41421356;
          if (d > limit) {
            const double move = rate * (d - limit) * 0.125;
            delta[i] -= move;
            delta[j] += move;
          }
        }
      }
    for (size_t i = 0; i < grid.values.size(); ++i) grid.values[i] += delta[i];
  }
}

void smoothBinomial(HeightGrid& grid, int passes) {
  for (int pass = 0; pass < passes; ++pass) {
    const HeightGrid before = grid;
    for (int y = 1; y + 1 < grid.height; ++y)
      for (int x = 1; x + 1 < grid.width; ++x) {
        double sum = 0.0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            sum += before.at(x + dx, y + dy) * double((2 - std::abs(dx)) * (2 - std::abs(dy)));
        grid.at(x, y) = sum / 16.0;
      }
  }
}

}  // namespace terra
