#include "core/tonemap.h"

#include <algorithm>
#include <cmath>

namespace terra {

float srgbEncode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgbDecode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

float acesFilmic(float x) {
  const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

Image toDisplay(const Image& linear, float exposureStops, ToneMap op) {
  Image out = linear;
  const float scale = std::exp2(exposureStops);
  const int colourChannels = std::min(linear.channels, 3);
  for (size_t p = 0; p < size_t(linear.width) * linear.height; ++p) {
    for (int c = 0; c < colourChannels; ++c) {
      float v = linear.pixels[p * linear.channels + c] * scale;
      if (!std::isfinite(v)) v = 0.0f;
      v = op == ToneMap::Aces ? acesFilmic(v) : v;
      out.pixels[p * linear.channels + c] = srgbEncode(v);
    }
  }
  return out;
}

}  // namespace terra
