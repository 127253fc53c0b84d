// The sky's frame: sky.rotation turns the sky (its image, its sun and its clouds) about
// +y, by rotationDeg degrees. SkyTurn holds the turn's sine and cosine, so that a loop
// over many directions pays for them once.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace terra {

struct SkyTurn {
  double cosine = 1.0, sine = 0.0;

  explicit SkyTurn(double rotationDeg)
      : cosine(std::cos(glm::radians(rotationDeg))), sine(std::sin(glm::radians(rotationDeg))) {}

  // A world direction (or a ground offset) in the sky's frame.
  glm::dvec3 skyFromWorld(const glm::dvec3& d) const {
    return {cosine * d.x + sine * d.z, d.y, -sine * d.x + cosine * d.z};
  }
  glm::dvec3 worldFromSky(const glm::dvec3& d) const {
    return {cosine * d.x - sine * d.z, d.y, sine * d.x + cosine * d.z};
  }
};

}  // namespace terra
