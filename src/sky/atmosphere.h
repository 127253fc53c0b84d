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
