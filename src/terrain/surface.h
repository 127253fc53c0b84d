// C++ (double precision) instance of shaders/terrain/surface.glsl: the same source
// text, compiled with real = double and glm's vector types.
#pragma once

#include <glm/glm.hpp>

namespace terra::surface {

using real = double;
using vec2 = glm::dvec2;
using vec4 = glm::dvec4;
using glm::abs;
using glm::max;
using glm::min;
using glm::sqrt;

#define TM_FN inline
#include "../../shaders/terrain/surface.glsl"
#undef TM_FN

}  // namespace terra::surface
