#include "sky/atmosphere.h"

#include <cmath>

namespace terra {

bool opticalDepthToSpace(const glm::dvec3& pos, const glm::dvec3& dir, int steps,
                         glm::dvec2& depth) {
  using namespace atmosphere;
  // The exit through the top sphere: the far root of |pos + t dir| = Ra.
  const double b = glm::dot(pos, dir), c = glm::dot(pos, pos) - kTopRadiusMetres * kTopRadiusMetres;
  const double tExit = -b + std::sqrt(std::max(b * b - c, 0.0));
  const double ds = tExit / steps;
  depth = glm::dvec2(0.0);
  for (int i = 0; i < steps; ++i) {
    const double h = glm::length(pos + dir * (ds * (i + 0.5))) - kPlanetRadiusMetres;
    if (h < 0.0) return false;
    depth += glm::dvec2(std::exp(-h / kRayleighScaleHeightMetres),
                        std::exp(-h / kMieScaleHeightMetres)) *
             ds;
  }
  return true;
}

glm::dvec3 sunTransmittance(const glm::dvec3& sunDirection, double turbidity) {
  using namespace atmosphere;
  glm::dvec2 depth;
  // One metre up, so that a sun on the horizon is not lost to the first step's rounding.
  if (!opticalDepthToSpace({0.0, kPlanetRadiusMetres + 1.0, 0.0}, glm::normalize(sunDirection), 64,
                           depth))
    return glm::dvec3(0.0);
  const double mie = kMieScatteringPerTurbidity * turbidity * kMieExtinctionPerScattering;
  return glm::exp(-(kRayleighScattering * depth.x + glm::dvec3(mie * depth.y)));
}

}  // namespace terra
