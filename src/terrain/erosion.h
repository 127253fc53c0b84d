// Erosion for generated heightmaps (tools/terragen.cpp), on a grid of heights normalised
// to the map's range:
// - by water, droplets after Beyer 2015 ("Implementation of a method for hydraulic
//   erosion", after Mei, Decaudin & Hu 2007): each droplet runs down the bilinear
//   gradient with some inertia, takes up sediment where it runs fast and lays it down
//   where it slows or climbs, which carves branching gullies and fills valley floors;
// - by gravity, thermal erosion (Musgrave, Kolb & Mace 1989): material slides from a
//   sample to each neighbour below it that is steeper than the talus angle;
// - and a binomial filter, for the roughness the droplets leave.
// All run on one thread, so that a seed gives the same map on every machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace terra {

// A row-major grid of heights in units of the map's range (0..1 before erosion).
struct HeightGrid {
  int width = 0, height = 0;
  std::vector<double> values;
  double& at(int x, int y) { return values[size_t(y) * size_t(width) + size_t(x)]; }
  double at(int x, int y) const { return values[size_t(y) * size_t(width) + size_t(x)]; }
};

struct WaterErosionParams {
  int droplets = 0;
  uint32_t seed = 1;
  // The range's height in samples (range metres / sample spacing metres): the rules
  // below see slopes in samples of height per sample, as the terrain will have them.
  double reliefSamples = 200.0;
  double inertia = 0.05;        // share of a droplet's direction kept from its last step
  double capacityFactor = 4.0;  // sediment a droplet can carry per unit speed x water x drop
  double minCapacity = 0.01;    // samples of height: what it can carry on the flat
  double depositRate = 0.3;     // share of the excess laid down per step
  double erodeRate = 0.3;       // share of the spare capacity taken up per step
  double evaporation = 0.015;   // share of the water lost per step
  double gravity = 4.0;         // speed gained per sample of drop
  int maxSteps = 64;            // steps of one sample each
  int brushRadius = 3;          // samples: erosion spreads over a disc this wide
};

// What the droplets moved, in samples of height summed over the grid: eroded less
// deposited is what they carried off the map or still held when they dried up.
struct ErosionTally {
  double eroded = 0, deposited = 0;
};

ErosionTally erodeByWater(HeightGrid& grid, const WaterErosionParams& params);

// iterations passes; talus in units of the range per sample along an axis (sqrt 2 times
// it along a diagonal); rate: the share of the excess moved per pass. Conserves the
// grid's total height exactly (up to rounding); the border samples only receive.
void erodeByTalus(HeightGrid& grid, int iterations, double talus, double rate);

// Smooths the grid by passes of the 3x3 binomial filter (1 2 1 / 4 each way), the border
// samples held. Droplets leave roughness a few samples across (each lays sediment on the
// four samples around it, each erodes a disc): hollows a metre or two deep that a low sun
// fills with pixel-sized hard shadows. One pass removes most of it and keeps the gullies,
// which are wider than the droplets' brush.
void smoothBinomial(HeightGrid& grid, int passes);

}  // namespace terra
