#include "scene/camera_path.h"

#include <algorithm>

#include "core/error.h"

namespace terra {

CameraKey evaluateCameraPath(const std::vector<CameraKey>& keys, double t) {
  TM_CHECK(!keys.empty());
  if (keys.size() == 1 || t <= keys.front().timeSeconds)
    return {t, keys.front().position, keys.front().lookAt};
  if (t >= keys.back().timeSeconds) return {t, keys.back().position, keys.back().lookAt};
  const size_t n = keys.size();
  size_t i = 0;
  while (i + 2 < n && keys[i + 1].timeSeconds <= t) ++i;
  const CameraKey &k0 = keys[i], &k1 = keys[i + 1];
  const double dt = k1.timeSeconds - k0.timeSeconds;
  // Tangents, units per second: central differences, one-sided at the ends.
  auto tangent = [&](size_t j, glm::dvec3 CameraKey::*field) {
    const size_t a = j == 0 ? 0 : j - 1, b = std::min(j + 1, n - 1);
    return (keys[b].*field - keys[a].*field) / (keys[b].timeSeconds - keys[a].timeSeconds);
  };
  const double s = (t - k0.timeSeconds) / dt, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  auto hermite = [&](glm::dvec3 CameraKey::*field) {
    return h00 * (k0.*field) + h10 * dt * tangent(i, field) + h01 * (k1.*field) +
           h11 * dt * tangent(i + 1, field);
  };
  return {t, hermite(&CameraKey::position), hermite(&CameraKey::lookAt)};
}

}  // namespace terra
