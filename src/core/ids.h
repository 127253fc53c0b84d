// C++ instance of shaders/common/ids.glsl: the IDs, binding points and capacities that
// C++ and GLSL share, compiled from the same source text.
#pragma once

namespace terra::ids {

#define TM_ID inline constexpr int
#include "../../shaders/common/ids.glsl"
#undef TM_ID

}  // namespace terra::ids
