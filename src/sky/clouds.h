// A layer of cumulus clouds in the procedural sky, rendered into the sky cube with it
// (sky/cubemap.cpp), so that a frame pays nothing for them and the image-based lighting
// sees them. The layer is a spherical shell over the planet of sky/atmosphere.h, its
// density a fractal sum of simplex noise (Perlin 2001) thresholded by the coverage
// and eroded towards the tops. It is ray marched with the energy-conserving step of
// Hillaire 2016 ("Physically Based Sky, Atmosphere and Cloud Rendering in Frostbite"):
// sunlight through the atmosphere's transmittance, scattered with a two-lobe
// Henyey-Greenstein phase and the multiple-scattering octaves of Wrenninge et al. 2013
// ("Oz: The Great and Volumetric"), plus sky light as an isotropic ambient term. The air
// between the eye and the cloud hazes it towards the clear sky behind.
//
// The eye is at sea level under the layer, as for the rest of the procedural sky: a
// camera above the clouds still sees them from below. Their shadow on the ground is a
// map (bakeCloudShadowMap) of the layer's transmittance towards the sun, with the layer
// taken as flat: the sky cube's clouds are seen from the world's origin, and the shadows
// are of the same pattern there.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace terra {

// What the layer needs of the sky it sits in, in the sky's frame (y up).
struct CloudLighting {
  glm::dvec3 sunDirection{0.0, 1.0, 0.0};  // unit, towards the sun
  double sunIrradiance = 3.0;              // at the top of the atmosphere, as the scene's sun
  double turbidity = 2.0;                  // the sky's aerosols (for the sun's colour)
  glm::dvec3 skyRadiance{0.0};             // clear sky light on the layer's tops (zenith)
  glm::dvec3 groundRadiance{0.0};          // light from the ground on its base
};

// The layer along one view direction.
struct CloudSample {
  glm::dvec3 radiance{0.0};          // scattered towards the eye, at the layer (before the air)
  double transmittance = 1.0;        // what the layer lets through, 0 ... 1
  glm::dvec3 airTransmittance{1.0};  // of the air between the eye and the layer
};

// Traces the layer along unit direction d (sky frame) from an eye at sea level. jitter in
// [0, 1) offsets the march's first step, to trade banding for fine noise; texelRadians is
// the angle one texel of the cube spans, so that detail finer than it is left out rather
// than aliased (0: all of it).
CloudSample traceClouds(const CloudsDesc& clouds, const CloudLighting& light, const glm::dvec3& d,
                        double jitter, double texelRadians);

// The clear-sky radiance behind a cloud sample, composited: the layer's light hazed by
// the air in front of it, over the clear sky where the layer lets it through.
glm::dvec3 compositeClouds(const glm::dvec3& clearSky, const CloudSample& s);

// The layer's shadow, for a sun in direction toSun (world, unit): over a square of the
// ground, sideMetres a side, centred on world (x, z) centre, the transmittance of the
// layer along the ray to the sun that crosses the layer's base at each texel's centre.
// The pattern is the sky's, turned by skyRotationDeg as sky.rotation turns it. A point p
// below the layer reads it where its ray to the sun crosses the base, the sun's elevation
// taken as at least asin(kCloudShadowMinSunSine) (a lower sun's path through the layer
// would be longer than the map can hold; the air has dimmed such a sun anyway); a sun
// below the horizon casts none. Rows run along z, texels along x.
inline constexpr double kCloudShadowMinSunSine = 0.1;
struct CloudShadowMap {
  int size = 0;                      // texels a side
  std::vector<float> transmittance;  // size * size, 0 ... 1
};
CloudShadowMap bakeCloudShadowMap(const CloudsDesc& clouds, const glm::dvec3& toSun,
                                  double skyRotationDeg, const glm::dvec2& centre,
                                  double sideMetres, int size);

// The layer's density at a point (x, z in metres along the ground, heightMetres above
// sea level) as an extinction coefficient, 1/m: 0 outside the layer. For tests.
double cloudExtinctionPerMetre(const CloudsDesc& clouds, double xMetres, double zMetres,
                               double heightMetres);

}  // namespace terra
