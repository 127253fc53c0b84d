#include "core/mip_chain.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parallel.h"
#include "core/tonemap.h"

namespace terra {

namespace {

// One axis of the reduction: destination texel i takes taps[i].count source texels from
// taps[i].first on, with weights summing to 1.
struct Taps {
  int first = 0, count = 0;
  float weight[3] = {0.0f, 0.0f, 0.0f};
};

std::vector<Taps> axisTaps(int sourceSize, int destSize) {
  std::vector<Taps> taps(static_cast<size_t>(destSize));
  // Destination texel i covers [i s, (i + 1) s) in source texels, s = source / dest.
  const double span = double(sourceSize) / destSize;
  for (int i = 0; i < destSize; ++i) {
    const double lo = i * span, hi = (i + 1) * span;
    Taps& t = taps[size_t(i)];
    t.first = int(lo);
    for (int k = t.first; k < sourceSize && k < hi; ++k) {
      const double overlap = std::min(hi, double(k + 1)) - std::max(lo, double(k));
      if (overlap <= 1e-9) continue;  // a rounding sliver of the next texel, not a tap
      TM_CHECK(t.count < 3);
      t.weight[t.count++] = float(overlap / span);
    }
  }
  return taps;
}

}  // namespace

Image halveImage(const float* pixels, int width, int height, int channels) {
  TM_CHECK(width > 0 && height > 0 && channels > 0);
  const int w = std::max(1, width / 2), h = std::max(1, height / 2), ch = channels;
  const std::vector<Taps> tx = axisTaps(width, w), ty = axisTaps(height, h);
  Image out = makeImage(w, h, ch);
  auto row = [&](int y) {
    const Taps& vy = ty[size_t(y)];
    for (int x = 0; x < w; ++x) {
      const Taps& vx = tx[size_t(x)];
      float* dst = &out.at(x, y, 0);
      for (int j = 0; j < vy.count; ++j)
        for (int i = 0; i < vx.count; ++i) {
          const float wgt = vy.weight[j] * vx.weight[i];
          const float* src = pixels + (size_t(vy.first + j) * width + vx.first + i) * ch;
          for (int c = 0; c < ch; ++c) dst[c] += wgt * src[c];
        }
    }
  };
  // Threads only where there is work enough to repay starting them.
  if (size_t(w) * h * ch < 65536)
    for (int y = 0; y < h; ++y) row(y);
  else
    parallelRows(h, row);
  return out;
}

Image halveImage(const Image& img) {
  TM_CHECK(img.pixels.size() == size_t(img.width) * img.height * img.channels);
  return halveImage(img.pixels.data(), img.width, img.height, img.channels);
}

std::vector<Image> mipLevelsBelow(const float* pixels, int width, int height, int channels) {
  const int levels = mipLevelCount(std::max(width, height));
  std::vector<Image> below;
  below.reserve(size_t(levels - 1));
  for (int l = 1; l < levels; ++l)
    below.push_back(l == 1 ? halveImage(pixels, width, height, channels)
                           : halveImage(below.back()));
  return below;
}

std::vector<Srgb8Level> srgb8MipChain(const Image& encoded) {
  TM_CHECK(encoded.channels >= 1);
  const size_t texels = size_t(encoded.width) * encoded.height;
  Image linear = makeImage(encoded.width, encoded.height, 3);
  for (size_t p = 0; p < texels; ++p)
    for (int c = 0; c < 3; ++c)
      linear.pixels[p * 3 + c] = std::clamp(
          encoded.pixels[p * encoded.channels + std::min(c, encoded.channels - 1)], 0.0f, 1.0f);
  const auto toByte = [](float v) {
    return uint8_t(std::nearbyint(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  const auto pack = [&](const Image& img, bool encode) {
    Srgb8Level level{img.width, img.height,
                     std::vector<uint8_t>(size_t(img.width) * img.height * 4, 255)};
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
      for (int c = 0; c < 3; ++c) {
        const float v = img.pixels[p * 3 + c];
        level.rgba[p * 4 + c] = toByte(encode ? srgbEncode(v) : v);
      }
    return level;
  };
  std::vector<Srgb8Level> chain;
  chain.push_back(pack(linear, false));
  for (float& v : linear.pixels) v = srgbDecode(v);
  for (const Image& level : mipLevelsBelow(linear.pixels.data(), linear.width, linear.height, 3))
    chain.push_back(pack(level, true));
  return chain;
}

}  // namespace terra
