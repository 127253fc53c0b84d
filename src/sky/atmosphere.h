// The clear-sky atmosphere, written once: the procedural sky (sky/cubemap.cpp, single
// scattering after Nishita et al. 1993) and the aerial perspective over the terrain
// (shaders/lighting/fog.glsl) use the same scattering coefficients and scale heights,
// so that distant ranges fade into the sky they stand against. Coefficients are at sea
// level (world y = 0), 1/m, per linear RGB channel (Bruneton & Neyret 2008; Hillaire
// 2020).
#pragma once

#include <glm/glm.hpp>

namespace terra::atmosphere {

inline constexpr double kPlanetRadiusMetres = 6360e3;
inline constexpr double kTopRadiusMetres = 6420e3;
inline constexpr double kRayleighScaleHeightMetres = 7994.0;
inline constexpr double kMieScaleHeightMetres = 1200.0;
inline const glm::dvec3 kRayleighScattering{5.802e-6, 13.558e-6, 33.1e-6};  // 1/m
inline constexpr double kMieScatteringPerTurbidity = 3.996e-6;              // 1/m
inline constexpr double kMieExtinctionPerScattering = 1.11;  // aerosols absorb a little
inline constexpr double kMieAnisotropy = 0.76;               // Cornette-Shanks g

}  // namespace terra::atmosphere

namespace terra {

// Optical depths (Rayleigh, Mie) of unit-density air, metres, from pos (planet-centred,
// metres) along unit dir to the top of the atmosphere, by the midpoint rule in steps;
// false when the planet is in the way (the light is shadowed).
bool opticalDepthToSpace(const glm::dvec3& pos, const glm::dvec3& dir, int steps,
                         glm::dvec2& depth);

// What the atmosphere leaves of sunlight towards unit sunDirection (world, y up), per
// channel, for an observer at sea level: 0 below the horizon. Red at sunset.
glm::dvec3 sunTransmittance(const glm::dvec3& sunDirection, double turbidity);

}  // namespace terra
