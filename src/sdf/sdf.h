// C++ (double precision) instance of shaders/sdf/primitives.glsl: the same source text
// with real = double and glm's vector types, for the CPU reference and the tests.
#pragma once

#include <cmath>
#include <glm/glm.hpp>

namespace terra::sdf {

using real = double;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using glm::abs;
using glm::clamp;
using glm::dot;
using glm::floor;
using glm::length;
using glm::max;
using glm::min;
using glm::sqrt;
using std::acos;
using std::cos;
using std::floor;
using std::log;
using std::pow;
using std::sin;
inline double atan(double y, double x) {
  return std::atan2(y, x);
}

#define TM_FN inline
#include "../../shaders/sdf/primitives.glsl"
#undef TM_FN

}  // namespace terra::sdf
