// Erosion for generated maps (terrain/erosion.h): known answers first (a flat map stays
// as it is, the talus rule conserves material and relaxes every slope towards its
// angle), then properties of the droplets on a tilted plane: what they take and lay down
// accounts for the change in the map, nothing is dug below the ground, the border is the
// base level water runs off to, the same seed
// gives the same map, and water running down a slope cuts channels across it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "terrain/erosion.h"

using namespace terra;

namespace {

HeightGrid flatGrid(int size, double h) {
  return {size, size, std::vector<double>(size_t(size) * size, h)};
}

// A plane falling along +y by slopeSamples samples of height per sample (at relief 200),
// with noise of a tenth of a sample so that droplets have something to choose between.
HeightGrid tiltedPlane(int size, double slopeSamples, uint32_t seed) {
  HeightGrid g = flatGrid(size, 0.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      g.at(x, y) = (double(size - y) * slopeSamples + noise(rng) + 1.0) / 200.0;
  return g;
}

double total(const HeightGrid& g) {
  return std::accumulate(g.values.begin(), g.values.end(), 0.0);
}

// The roughness across the slope: the RMS of the second difference along x, in samples
// of height, over the interior rows.
double crossSlopeRoughness(const HeightGrid& g) {
  double sum = 0;
  int n = 0;
  for (int y = 8; y < g.height - 8; ++y)
    for (int x = 8; x < g.width - 8; ++x) {
      const double d2 = (g.at(x - 1, y) - 2 * g.at(x, y) + g.at(x + 1, y)) * 200.0;
      sum += d2 * d2;
      ++n;
    }
  return std::sqrt(sum / n);
}

WaterErosionParams dropletsFor(const HeightGrid& g, uint32_t seed) {
  WaterErosionParams p;
  p.droplets = g.width * g.height;
  p.seed = seed;
  p.reliefSamples = 200.0;
  return p;
}

}  // namespace

TEST(Erosion, AFlatMapIsLeftAsItIs) {
  HeightGrid g = flatGrid(64, 0.5);
  const HeightGrid before = g;
  const ErosionTally tally = erodeByWater(g, dropletsFor(g, 3));
  EXPECT_EQ(g.values, before.values);
  EXPECT_EQ(tally.eroded, 0.0);
  EXPECT_EQ(tally.deposited, 0.0);
  erodeByTalus(g, 10, 0.01, 0.5);
  EXPECT_EQ(g.values, before.values);
}

TEST(Erosion, TalusConservesMaterialAndRelaxesSlopesTowardsItsAngle) {
  // A one-sample spike of 1 on a flat of 0: far steeper than a talus of 0.05.
  HeightGrid g = flatGrid(33, 0.0);
  g.at(16, 16) = 1.0;
  const double talus = 0.05;
  auto steepest = [&] {
    double m = 0;
    for (int y = 0; y + 1 < g.height; ++y)
      for (int x = 0; x + 1 < g.width; ++x)
        m = std::max(
            {m, std::abs(g.at(x, y) - g.at(x + 1, y)), std::abs(g.at(x, y) - g.at(x, y + 1))});
    return m;
  };
  double previous = steepest();
  for (int round = 0; round < 5; ++round) {
    erodeByTalus(g, 40, talus, 0.5);
    EXPECT_NEAR(total(g), 1.0, 1e-12);
    const double now = steepest();
    EXPECT_LT(now, previous);
    previous = now;
  }
  EXPECT_LT(previous, talus * 1.5);
  EXPECT_GT(*std::min_element(g.values.begin(), g.values.end()), -1e-15);
}

TEST(Erosion, DropletsAccountForWhatTheyMoveAndDigNothingBelowTheGround) {
  HeightGrid g = tiltedPlane(96, 0.5, 11);
  const double before = total(g);
  const double lowest = *std::min_element(g.values.begin(), g.values.end());
  const ErosionTally tally = erodeByWater(g, dropletsFor(g, 5));
  EXPECT_GT(tally.eroded, 0.0);
  EXPECT_GT(tally.deposited, 0.0);
  // Every sample taken or laid down is in the tally (samples of height / relief).
  EXPECT_NEAR(total(g) - before, (tally.deposited - tally.eroded) / 200.0,
              1e-9 * std::max(before, 1.0));
  // Droplets that run off the bottom edge carry their sediment away: the map loses.
  EXPECT_GT(tally.eroded, tally.deposited);
  EXPECT_GE(*std::min_element(g.values.begin(), g.values.end()), std::min(lowest, 0.0));
  for (double v : g.values) EXPECT_TRUE(std::isfinite(v));
}

TEST(Erosion, TheBorderIsTheBaseLevelAndNothingIsCarvedBelowIt) {
  // A cone whose flanks run off every edge: water leaves the map at the border, which
  // must erode no lower (it once sank to -13 range units here, a trench without limit).
  const int n = 129;
  HeightGrid g = flatGrid(n, 0.0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      g.at(x, y) = 1.0 - std::hypot(x - 64.0, y - 64.0) / 100.0 +
                   0.01 * std::sin(x * 0.7) * std::cos(y * 0.9);
  const HeightGrid before = g;
  WaterErosionParams p = dropletsFor(g, 8);
  p.reliefSamples = 40.0;
  erodeByWater(g, p);
  double lowestBorder = 1e9;
  for (int i = 0; i < n; ++i)
    for (auto [x, y] : {std::pair{i, 0}, {i, n - 1}, {0, i}, {n - 1, i}}) {
      EXPECT_GE(g.at(x, y), before.at(x, y));  // deposits only
      lowestBorder = std::min(lowestBorder, before.at(x, y));
    }
  EXPECT_GE(*std::min_element(g.values.begin(), g.values.end()), lowestBorder - 1.0 / 40.0);
  EXPECT_NE(g.values, before.values);
}

TEST(Erosion, TheSameSeedGivesTheSameMapAndAnotherSeedAnother) {
  HeightGrid a = tiltedPlane(64, 0.5, 2), b = a, c = a;
  erodeByWater(a, dropletsFor(a, 9));
  erodeByWater(b, dropletsFor(b, 9));
  erodeByWater(c, dropletsFor(c, 10));
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
}

TEST(Erosion, WaterRunningDownASlopeCutsChannelsAcrossIt) {
  HeightGrid g = tiltedPlane(128, 0.5, 4);
  const double before = crossSlopeRoughness(g);
  erodeByWater(g, dropletsFor(g, 1));
  const double after = crossSlopeRoughness(g);
  // The plane's roughness is its noise, about a tenth of a sample; channels a few samples
  // wide and deep make it many times that.
  EXPECT_GT(after, 4.0 * before) << "before " << before << " after " << after;
  // And they run down the slope: a row's departures from its mean height persist into
  // the row 4 samples below, where the noise they grew from was independent.
  auto rowCorrelation = [](const HeightGrid& m, int gap) {
    double sxy = 0, sxx = 0, syy = 0;
    for (int y = 8; y + gap < m.height - 8; ++y) {
      double meanA = 0, meanB = 0;
      for (int x = 8; x < m.width - 8; ++x) {
        meanA += m.at(x, y);
        meanB += m.at(x, y + gap);
      }
      meanA /= m.width - 16;
      meanB /= m.width - 16;
      for (int x = 8; x < m.width - 8; ++x) {
        const double a = m.at(x, y) - meanA, b = m.at(x, y + gap) - meanB;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
      }
    }
    return sxy / std::sqrt(sxx * syy);
  };
  EXPECT_LT(std::abs(rowCorrelation(tiltedPlane(128, 0.5, 4), 4)), 0.1);
  EXPECT_GT(rowCorrelation(g, 4), 0.35);  // 0.49 at this seed
}

TEST(Erosion, TheBinomialPassKeepsPlanesAndSpreadsASpikeOverItsNeighbours) {
  HeightGrid ramp = flatGrid(16, 0.0);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ramp.at(x, y) = 0.01 * x + 0.02 * y + 0.1;
  const HeightGrid before = ramp;
  smoothBinomial(ramp, 3);
  for (size_t i = 0; i < ramp.values.size(); ++i)
    EXPECT_NEAR(ramp.values[i], before.values[i], 1e-12);
  HeightGrid spike = flatGrid(9, 0.0);
  spike.at(4, 4) = 1.0;
  smoothBinomial(spike, 1);
  EXPECT_DOUBLE_EQ(spike.at(4, 4), 0.25);
  EXPECT_DOUBLE_EQ(spike.at(3, 4), 0.125);
  EXPECT_DOUBLE_EQ(spike.at(3, 3), 0.0625);
  EXPECT_NEAR(total(spike), 1.0, 1e-12);
  EXPECT_EQ(spike.at(0, 0), 0.0);
}
