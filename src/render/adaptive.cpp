#include "render/adaptive.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parallel.h"

namespace terra {

AdaptiveSampler::AdaptiveSampler(int width, int height, double threshold, double exposureScale)
    : width_(width),
      height_(height),
      threshold_(threshold),
      exposureScale_(exposureScale),
      active_(size_t(width) * size_t(height), 1),
      unconverged_(size_t(width) * size_t(height), 1),
      samples_(size_t(width) * size_t(height), 0.0f),
      activeCount_(long(width) * long(height)) {
  TM_CHECK(width > 0 && height > 0 && threshold >= 0.0 && exposureScale > 0.0);
}

int AdaptiveSampler::minimumSamples(int spp) {
  return std::min(spp, std::max(4, spp / 16));
}

long AdaptiveSampler::update(const std::vector<float>& sums) {
  TM_CHECK(sums.size() == active_.size() * 4);
  // Each active pixel's own verdict: the standard error of its mean exposed luminance
  // against the threshold times that mean (or the dark floor).
  for (size_t p = 0; p < active_.size(); ++p) {
    if (!active_[p]) {
      unconverged_[p] = 0;
      continue;
    }
    const double n = samples_[p];
    if (n < 2.0) {
      unconverged_[p] = 1;
      continue;
    }
    const float* s = &sums[p * 4];
    const double mean =
        (kLuminanceWeights[0] * s[0] + kLuminanceWeights[1] * s[1] + kLuminanceWeights[2] * s[2]) /
        n;
    const double variance = std::max(double(s[3]) / n - mean * mean, 0.0) * n / (n - 1.0);
    const double error = std::sqrt(variance / n) * exposureScale_;
    const double allowed = threshold_ * std::max(mean * exposureScale_, kAdaptiveDarkFloor);
    // A non-finite sum never converges (it is counted as a NaN pixel at the end anyway).
    unconverged_[p] = !(error <= allowed);
  }
  return settleBlocks();
}

long AdaptiveSampler::stopSmooth(const std::vector<float>& display, int channels, double contrast) {
  TM_CHECK(channels > 0 && display.size() == active_.size() * size_t(channels) && contrast > 0.0);
  // Each pixel's verdict is its own: row by row on every core.
  parallelRows(height_, [&](int y) {
    for (int x = 0; x < width_; ++x) {
      const size_t p = size_t(y) * size_t(width_) + size_t(x);
      bool edge = false;
      for (int c = 0; c < channels && !edge; ++c) {
        float lo = display[p * channels + c], hi = lo;
        for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height_ - 1); ++ny)
          for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width_ - 1); ++nx) {
            const float v = display[(size_t(ny) * size_t(width_) + size_t(nx)) * channels + c];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
        edge = !(hi - lo <= contrast);
      }
      unconverged_[p] = active_[p] && edge;
    }
  });
  return settleBlocks();
}

long AdaptiveSampler::settleBlocks() {
  activeCount_ = 0;
  const int b = kAdaptiveBlock;
  for (int by = 0; by < height_; by += b)
    for (int bx = 0; bx < width_; bx += b) {
      const size_t corner = size_t(by) * size_t(width_) + size_t(bx);
      if (!active_[corner]) continue;
      bool goOn = false;
      for (int y = std::max(by - 1, 0); y <= std::min(by + b, height_ - 1) && !goOn; ++y)
        for (int x = std::max(bx - 1, 0); x <= std::min(bx + b, width_ - 1); ++x)
          if (unconverged_[size_t(y) * size_t(width_) + size_t(x)]) {
            goOn = true;
            break;
          }
      for (int y = by; y < std::min(by + b, height_); ++y)
        for (int x = bx; x < std::min(bx + b, width_); ++x) {
          active_[size_t(y) * size_t(width_) + size_t(x)] = goOn;
          activeCount_ += goOn;
        }
    }
  return activeCount_;
}

void AdaptiveSampler::countPass() {
  for (size_t p = 0; p < active_.size(); ++p) samples_[p] += float(active_[p]);
}

bool AdaptiveSampler::anyActiveIn(int x0, int y0, int x1, int y1) const {
  for (int y = std::max(y0, 0); y < std::min(y1, height_); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, width_); ++x)
      if (active_[size_t(y) * size_t(width_) + size_t(x)]) return true;
  return false;
}

}  // namespace terra
