#include "sky/dfg.h"

#include <cmath>
#include <numbers>

namespace terra {

glm::dvec2 hammersley(unsigned i, unsigned n) {
  unsigned bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return {double(i) / double(n), double(bits) * 2.3283064365386963e-10};
}

glm::dvec3 importanceSampleGgx(glm::dvec2 xi, double roughness) {
  const double a = roughness * roughness;
  const double phi = 2.0 * std::numbers::pi * xi.x;
  const double cosTheta = std::sqrt((1.0 - xi.y) / (1.0 + (a * a - 1.0) * xi.y));
  const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

std::vector<glm::vec2> computeDfgLut(int size, int samples) {
  std::vector<glm::vec2> lut(size_t(size) * size);
  for (int r = 0; r < size; ++r) {
    const double roughness = (r + 0.5) / size;
    const double a = roughness * roughness;
    const double k = a / 2.0;  // Schlick-Smith k for image-based lighting
    for (int c = 0; c < size; ++c) {
      const double nv = (c + 0.5) / size;
      const glm::dvec3 v(std::sqrt(1.0 - nv * nv), 0.0, nv);
      double A = 0.0, B = 0.0;
      for (int i = 0; i < samples; ++i) {
        const glm::dvec3 h =
            importanceSampleGgx(hammersley(unsigned(i), unsigned(samples)), roughness);
        const glm::dvec3 l = 2.0 * glm::dot(v, h) * h - v;
        const double nl = l.z, nh = h.z, vh = std::max(glm::dot(v, h), 0.0);
        if (nl <= 0.0) continue;
        const double g = (nv / (nv * (1 - k) + k)) * (nl / (nl * (1 - k) + k));
        const double gVis = g * vh / (nh * nv);
        const double fc = std::pow(1.0 - vh, 5.0);
        A += (1.0 - fc) * gVis;
        B += fc * gVis;
      }
      lut[size_t(r) * size + c] = glm::vec2(float(A / samples), float(B / samples));
    }
  }
  return lut;
}

}  // namespace terra
