// C++ (double precision) instance of shaders/sdf/primitives.glsl: the same source text
// with real = double and glm's vector types, for the CPU reference and the tests.
#pragma once

#include <glm/glm.hpp>

namespace terra::sdf {

using real = double;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using glm::abs;
using glm::clamp;
using glm::dot;
using glm::length;
using glm::max;
using glm::min;
using glm::sqrt;

#define TM_FN inline
#include "../../shaders/sdf/primitives.glsl"
#undef TM_FN

}  // namespace terra::sdf
