#include "core/tonemap.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "core/parallel.h"

namespace terra {

// The shared display transforms, as C++ (glm stands in for GLSL's vector types).
namespace display {
using glm::clamp;
using glm::log2;
using glm::mat3;
using glm::max;
using glm::vec3;
using std::pow;
using namespace ids;
#define TM_FN inline
#include "../../shaders/common/tonemap.glsl"
#undef TM_FN
}  // namespace display

float srgbEncode(float x) {
  return display::srgbEncode(x);
}

float srgbDecode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

float acesFilmic(float x) {
  return display::acesFilmic(x);
}

Image toDisplay(const Image& linear, float exposureStops, ToneMap op) {
  Image out = linear;
  const float scale = std::exp2(exposureStops);
  const int channels = linear.channels;
  // Row by row on every core: a 1920x1080 image is about 0.1 s of tone curve on one.
  parallelRows(linear.height, [&](int y) {
    for (size_t p = size_t(y) * linear.width; p < size_t(y + 1) * linear.width; ++p) {
      const float* in = &linear.pixels[p * channels];
      glm::vec3 c(0.0f);
      for (int k = 0; k < std::min(channels, 3); ++k)
        c[k] = std::isfinite(in[k]) ? in[k] * scale : 0.0f;
      if (channels < 3) c = glm::vec3(c.x);  // grey
      const glm::vec3 d = display::displayTransform(c, int(op));
      for (int k = 0; k < std::min(channels, 3); ++k) out.pixels[p * channels + k] = d[k];
    }
  });
  return out;
}

float autoExposureStops(const Image& linear) {
  double sumLog = 0.0;
  size_t count = 0;
  const int channels = linear.channels;
  for (size_t p = 0; p < size_t(linear.width) * linear.height; ++p) {
    const float* in = &linear.pixels[p * channels];
    const double y = channels >= 3 ? luminance709(in[0], in[1], in[2]) : in[0];
    if (!std::isfinite(y) || y <= 0.0) continue;
    // Below 1e-4 is black to the eye; counting it would let a dark corner blow out the rest.
    sumLog += std::log(std::max(y, 1e-4));
    ++count;
  }
  if (count == 0) return 0.0f;
  return float(std::log2(0.18 / std::exp(sumLog / double(count))));
}

}  // namespace terra
