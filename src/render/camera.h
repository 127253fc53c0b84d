// The pinhole camera: an orthonormal basis from yaw/pitch or look_at. Kept in double;
// the shader works in camera-relative coordinates, so only differences of world
// positions ever reach float.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace terra {

struct CameraBasis {
  glm::dvec3 position;            // metres, world
  glm::dvec3 forward, right, up;  // unit vectors, world
  double tanHalfFovY;

  // Unit world direction through normalised device coordinates ndc in [-1, 1]^2
  // (+y up) for an image of the given aspect (width / height).
  glm::dvec3 rayDirection(glm::dvec2 ndc, double aspect) const;
  // Row-major world-to-camera matrix, camera looking down -z (OpenEXR convention).
  glm::dmat4 cameraFromWorld() const;
};

CameraBasis makeCamera(const CameraDesc& desc);

}  // namespace terra
