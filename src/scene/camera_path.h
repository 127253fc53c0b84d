// Camera paths: keyframes of position and look-at point, interpolated by a Catmull-Rom
// spline (cubic Hermite segments whose tangents are the central differences of the
// neighbouring keys over their times, one-sided at the ends: Catmull & Rom 1974, in the
// form for keys that are not evenly spaced in time). The curve passes through every key
// and is C1; before the first key and after the last it holds still.
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace terra {

struct CameraKey {
  double timeSeconds = 0.0;
  glm::dvec3 position{0.0};  // metres
  glm::dvec3 lookAt{0.0};    // metres
};

// keys: at least one, in strictly increasing time.
CameraKey evaluateCameraPath(const std::vector<CameraKey>& keys, double timeSeconds);

}  // namespace terra
