// Adaptive sampling (render.noise_threshold), in the manner of Cycles' adaptive sampling
// and of Pharr, Jakob & Humphreys, "Physically Based Rendering" 4th ed., sec. 2.1.3: each
// pixel keeps the sum of its samples' radiance and of their squared luminance; from
// these, the standard error of its mean luminance. A pixel whose error is below the
// threshold, relative to its own brightness, stops taking samples, unless a neighbour
// still takes them: the active set is dilated by one pixel (a rare bright sample in a
// neighbour is a warning) and kept whole over 4x4 blocks. Blocks, because llvmpipe shades
// 4x4 blocks and skips one only when all of its pixels are stopped: a block with one
// pixel going on costs as much as a full one, so all of it may as well improve (and a
// GPU's 2x2 quads lie within it). No GL here: the renderer reads the sums back, asks
// which pixels go on, and stops the rest by the depth test.
//
// Edge-adaptive antialiasing (render.aa_contrast), after Mitchell, "Generating
// antialiased images at low sampling densities" (SIGGRAPH 1987), judged once, on the
// first sample (the pixels' centres): a pixel whose 3x3 neighbourhood spans less than
// the contrast in every channel has no edge there for further samples to resolve, and
// stops. What is judged is the edge signal of shaders/render/terrain.frag, displayed: the
// image without the detail that is filtered by footprint (the terrain's textures, colour
// map and micro-relief, which one sample already averages over the pixel), beside the
// first surface's id, so that geometry's and shadows' edges and sparkle count and
// filtered texture does not, and every silhouette counts. A feature narrower than the
// pixels' spacing that no centre sees is missed (as by any first sampling), and a stopped
// pixel lies within about the contrast of its fully sampled value where the light varies
// smoothly across it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tonemap.h"

namespace terra {

// Rec. 709 luminance (core/tonemap.h), as the shader squares it (shaders/render/terrain.frag).
inline constexpr float kLuminanceWeights[3] = {
    float(kRec709Luminance[0]), float(kRec709Luminance[1]), float(kRec709Luminance[2])};

// The side of the blocks that stop together, pixels.
inline constexpr int kAdaptiveBlock = 4;

// The dark floor of the relative error: pixels darker than this (exposed linear
// luminance) are held to the error this brightness would be allowed.
inline constexpr double kAdaptiveDarkFloor = 0.02;

class AdaptiveSampler {
 public:
  // threshold: the largest relative standard error of a pixel's mean luminance (0.01:
  // 1%), or 0 where only stopSmooth judges; exposureScale: 2^exposure, so that the error
  // is judged as it will be seen.
  AdaptiveSampler(int width, int height, double threshold, double exposureScale);

  // The samples a pixel takes before it may stop, for a budget of spp: a sixteenth of
  // it, at least 4 (never more than spp).
  static int minimumSamples(int spp);

  // Judges every active pixel from the summed targets: RGBA per pixel, rgb = summed
  // radiance, a = summed squared luminance, in GL's row order (row 0 at the bottom).
  // Pixels stop by whole blocks, and stay stopped. Returns the pixels still active.
  long update(const std::vector<float>& sumsRgba);

  // Edge-adaptive antialiasing, after the first pass: display is that pass's edge signal
  // as it will be seen (display-encoded, in [0, 1], and ids; any channel count, in GL's
  // row order).
  // Stops, by whole blocks, the pixels with no neighbour of more than contrast
  // (display units) in any channel within their 3x3 neighbourhood, or beside one that
  // has. Returns the pixels still active.
  long stopSmooth(const std::vector<float>& display, int channels, double contrast);

  // Records one pass over the active pixels.
  void countPass();

  const std::vector<uint8_t>& active() const { return active_; }  // 1 = takes samples
  const std::vector<float>& samples() const { return samples_; }  // per pixel, taken so far
  long activeCount() const { return activeCount_; }
  bool anyActiveIn(int x0, int y0, int x1, int y1) const;  // pixels [x0, x1) x [y0, y1)

 private:
  // Sets active_ by whole blocks from unconverged_: a block goes on while any pixel in it
  // or beside it has not converged; a stopped block stays stopped.
  long settleBlocks();

  int width_, height_;
  double threshold_, exposureScale_;
  std::vector<uint8_t> active_, unconverged_;
  std::vector<float> samples_;
  long activeCount_;
};

}  // namespace terra
