// Adaptive sampling's verdicts (render/adaptive.h) on made-up sums with known answers:
// a constant pixel stops at once, a noisy one when its standard error has fallen below
// the threshold, its neighbours (by whole 4x4 blocks) go on with it, and nothing restarts;
// edge-adaptive antialiasing keeps the blocks about a step in the first sample only.
#include <gtest/gtest.h>

#include <cmath>

#include "render/adaptive.h"

using namespace terra;

namespace {

// Sums of n samples whose luminance alternates between mean - spread and mean + spread
// (grey, so every channel carries the luminance).
void setPixel(std::vector<float>& sums, int width, int x, int y, double mean, double spread,
              int n) {
  double sum = 0.0, squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = mean + (i % 2 ? spread : -spread);
    sum += v;
    squares += v * v;
  }
  float* p = &sums[(size_t(y) * width + x) * 4];
  p[0] = p[1] = p[2] = float(sum);
  p[3] = float(squares);
}

}  // namespace

TEST(Adaptive, MinimumSamplesAreASixteenthButAtLeastFour) {
  EXPECT_EQ(AdaptiveSampler::minimumSamples(1), 1);
  EXPECT_EQ(AdaptiveSampler::minimumSamples(4), 4);
  EXPECT_EQ(AdaptiveSampler::minimumSamples(16), 4);
  EXPECT_EQ(AdaptiveSampler::minimumSamples(256), 16);
}

TEST(Adaptive, ANoisyPixelGoesOnUntilItsErrorIsBelowTheThreshold) {
  const int w = 16, h = 12;
  AdaptiveSampler sampler(w, h, 0.1, 1.0);
  std::vector<float> sums(size_t(w) * h * 4);
  // The noisy pixel's samples are 0 and 2: mean 1, standard deviation about 1, so its
  // standard error 1/sqrt(n) meets 0.1 x 1 at about n = 100. The rest are constant.
  int n = 0;
  long active = 0;
  while (n < 400) {
    sampler.countPass();
    ++n;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) setPixel(sums, w, x, y, 1.0, (x == 3 && y == 4) ? 1.0 : 0.0, n);
    if (n < 2) continue;
    active = sampler.update(sums);
    if (n == 2) {
      // Constant pixels stopped at once; the noisy one and its neighbours (x 2..4,
      // y 3..5, grown to the 4x4 blocks x 0..7, y 0..7) go on: 64 pixels.
      EXPECT_EQ(active, 64);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          EXPECT_EQ(sampler.active()[size_t(y) * w + x], x <= 7 && y <= 7) << x << "," << y;
    }
    if (active == 0) break;
  }
  // After an even n the error is 1 / sqrt(n - 1), within 0.1 from n = 101 on; an odd
  // n's mean is a little under 1 and its error a little over: the first n is 102.
  EXPECT_EQ(n, 102);
  EXPECT_EQ(sampler.samples()[size_t(4) * w + 3], 102.0f);
  EXPECT_EQ(sampler.samples()[size_t(4) * w + 0], 102.0f);  // in the noisy one's block
  EXPECT_EQ(sampler.samples()[size_t(4) * w + 8], 2.0f);    // constant: stopped at once
}

TEST(Adaptive, DarkPixelsAreHeldToTheFloorAndExposureCounts) {
  const int w = 2, h = 2;
  std::vector<float> sums(size_t(w) * h * 4);
  // Mean 0.001 with spread 0.0005 after 16 samples: standard error 0.0005 / sqrt(15) =
  // 1.3e-4, well above 1% of the mean but below 1% of the dark floor (2e-4).
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) setPixel(sums, w, x, y, 0.001, 0.0005, 16);
  AdaptiveSampler plain(w, h, 0.01, 1.0);
  for (int i = 0; i < 16; ++i) plain.countPass();
  EXPECT_EQ(plain.update(sums), 0);
  // Seen 4 stops brighter, the same pixels are 16 times brighter and noisier: the error
  // now exceeds 1% of the (exposed) floor-raised mean.
  AdaptiveSampler bright(w, h, 0.01, 16.0);
  for (int i = 0; i < 16; ++i) bright.countPass();
  EXPECT_EQ(bright.update(sums), 4);
}

TEST(Adaptive, NonFiniteSumsNeverConvergeAndStoppedPixelsStayStopped) {
  const int w = 4, h = 2;
  std::vector<float> sums(size_t(w) * h * 4);
  AdaptiveSampler sampler(w, h, 0.05, 1.0);
  for (int i = 0; i < 4; ++i) sampler.countPass();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) setPixel(sums, w, x, y, 0.5, 0.0, 4);
  sums[0] = NAN;
  EXPECT_EQ(sampler.update(sums), 8);  // the NaN's block is the whole image here
  setPixel(sums, w, 0, 0, 0.5, 0.0, 4);
  EXPECT_EQ(sampler.update(sums), 0);
  // Noise appearing later in a stopped pixel's sums cannot restart it.
  setPixel(sums, w, 1, 1, 0.5, 0.5, 4);
  EXPECT_EQ(sampler.update(sums), 0);
  EXPECT_FALSE(sampler.anyActiveIn(0, 0, w, h));
}

namespace {

// A display image of w x h grey pixels (RGB), lo left of column edgeX and hi from it on.
std::vector<float> steppedImage(int w, int h, int edgeX, float lo, float hi) {
  std::vector<float> display(size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) display[(size_t(y) * w + x) * 3 + c] = x < edgeX ? lo : hi;
  return display;
}

}  // namespace

TEST(EdgeAntialiasing, AnEdgeKeepsItsBlocksAndFlatBlocksStop) {
  const int w = 16, h = 12;
  // A step of 0.05 between columns 5 and 6: the pixels whose 3x3 neighbourhood spans it
  // are columns 5 and 6, in the 4x4 blocks of columns 4..7; the blocks either side see
  // flat neighbourhoods even in their one-pixel ring (columns 4 and 7 are flat), and stop.
  const std::vector<float> display = steppedImage(w, h, 6, 0.2f, 0.25f);
  AdaptiveSampler sampler(w, h, 0.0, 1.0);
  sampler.countPass();
  EXPECT_EQ(sampler.stopSmooth(display, 3, 0.02), 4 * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      EXPECT_EQ(sampler.active()[size_t(y) * w + x], x >= 4 && x <= 7) << x << "," << y;
  // A step within the contrast is no edge.
  AdaptiveSampler lenient(w, h, 0.0, 1.0);
  EXPECT_EQ(lenient.stopSmooth(display, 3, 0.06), 0);
}

TEST(EdgeAntialiasing, AnyChannelsStepCountsAndStoppedPixelsStayStopped) {
  const int w = 8, h = 4;
  std::vector<float> display = steppedImage(w, h, 0, 0.5f, 0.5f);
  // Blue alone steps at pixel (3, 1): its neighbours in columns 2..4 span the step, so
  // both 4x4 blocks go on.
  display[(size_t(1) * w + 3) * 3 + 2] = 0.6f;
  AdaptiveSampler sampler(w, h, 0.0, 1.0);
  EXPECT_EQ(sampler.stopSmooth(display, 3, 0.05), 32);
  // Flat now: everything stops, and an edge later cannot restart a stopped block.
  EXPECT_EQ(sampler.stopSmooth(steppedImage(w, h, 0, 0.5f, 0.5f), 3, 0.05), 0);
  EXPECT_EQ(sampler.stopSmooth(steppedImage(w, h, 4, 0.0f, 1.0f), 3, 0.05), 0);
  EXPECT_FALSE(sampler.anyActiveIn(0, 0, w, h));
}
