#include "render/camera.h"

#include <cmath>

namespace terra {

CameraBasis makeCamera(const CameraDesc& d) {
  CameraBasis c;
  c.position = d.position;
  if (d.hasLookAt) {
    c.forward = glm::normalize(d.lookAt - d.position);
  } else {
    const double yaw = glm::radians(d.yawDeg), pitch = glm::radians(d.pitchDeg);
    c.forward = {std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                 -std::cos(yaw) * std::cos(pitch)};
  }
  // Looking straight up or down: any right vector in the horizontal plane will do; take
  // the one the yaw implies so that the image does not spin.
  glm::dvec3 worldUp(0.0, 1.0, 0.0);
  glm::dvec3 r = glm::cross(c.forward, worldUp);
  if (glm::length(r) < 1e-9) {
    const double yaw = glm::radians(d.yawDeg);
    r = {std::cos(yaw), 0.0, std::sin(yaw)};
  }
  c.right = glm::normalize(r);
  c.up = glm::cross(c.right, c.forward);
  c.tanHalfFovY = std::tan(glm::radians(d.fovYDeg) * 0.5);
  return c;
}

glm::dvec3 CameraBasis::rayDirection(glm::dvec2 ndc, double aspect) const {
  return glm::normalize(forward + right * (ndc.x * tanHalfFovY * aspect) +
                        up * (ndc.y * tanHalfFovY));
}

glm::dmat4 CameraBasis::cameraFromWorld() const {
  // Rows are the camera axes (right, up, -forward); translation brings the eye to 0.
  glm::dmat4 m(1.0);
  const glm::dvec3 back = -forward;
  const glm::dvec3 axes[3] = {right, up, back};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m[col][row] = axes[row][col];
    m[3][row] = -glm::dot(axes[row], position);
  }
  return m;
}

}  // namespace terra
