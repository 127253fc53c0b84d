// Cubemaps on the CPU: the one representation every sky becomes (six-face sets, cross
// and strip layouts, equirectangular panoramas, the gradient and the procedural sky),
// plus what is computed from it on the CPU: spherical-harmonic irradiance (Ramamoorthi &
// Hanrahan, "An Efficient Representation for Irradiance Environment Maps", SIGGRAPH
// 2001) and the sun's direction.
//
// Orientation. Faces are stored in GL order (+X, -X, +Y, -Y, +Z, -Z), each as seen from
// inside the cube with GL's face conventions (OpenGL 4.5 spec, table 8.19), row 0 at the
// top. GL's cube space is left-handed; terramarch's world is right-handed with y up, so
// a world direction d is looked up at cubeFromWorld(d) = (d.x, d.y, -d.z). Looking north
// (world -z) you see the +Z face ("pz", "posz", "front"), east (+x) the +X face
// ("px", "right"), with the images upright and not mirrored.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/image_io.h"
#include "sky/clouds.h"

namespace terra {

struct Cubemap {
  int size = 0;                // face edge, pixels
  std::array<Image, 6> faces;  // RGB linear radiance, GL face order

  glm::vec3 texel(int face, int x, int y) const {
    const Image& f = faces[size_t(face)];
    return {f.at(x, y, 0), f.at(x, y, 1), f.at(x, y, 2)};
  }
};

inline glm::dvec3 cubeFromWorld(const glm::dvec3& d) {
  return {d.x, d.y, -d.z};
}
inline glm::dvec3 worldFromCube(const glm::dvec3& c) {
  return {c.x, c.y, -c.z};
}

// Cube-space direction (not normalised) through face texel coordinates (s, t) in
// [0,1]^2, t = 0 at the top row; and its inverse, for a unit or any non-zero vector.
glm::dvec3 cubeDirection(int face, double s, double t);
void cubeFaceCoords(const glm::dvec3& cubeDir, int& face, double& s, double& t);

// Solid angle of texel (x, y) on a face of the given size, steradians.
double texelSolidAngle(int x, int y, int size);

// Bilinear lookup of the cube along a world direction (nearest face, clamped at edges).
glm::vec3 sampleCubemap(const Cubemap& cube, const glm::dvec3& worldDir);

// Spherical harmonics of radiance, bands 0-2, in the real basis order
// (0,0), (1,-1), (1,0), (1,1), (2,-2), (2,-1), (2,0), (2,1), (2,2), in world space.
struct SH9 {
  std::array<glm::dvec3, 9> c{};
};
SH9 projectSH9(const Cubemap& cube);
// Irradiance on a surface of world normal n, divided by pi: what a Lambertian albedo
// multiplies to give outgoing radiance.
glm::dvec3 shIrradianceOverPi(const SH9& sh, const glm::dvec3& n);
// The coefficients the shader takes: each band pre-scaled by A_l / pi (A_0 = pi,
// A_1 = 2pi/3, A_2 = pi/4), so that irradiance / pi = sum_i k_i Y_i(n).
std::array<glm::vec4, 9> shShaderCoefficients(const SH9& sh);

// The brightest region of the sky, as a world direction: the peak of a blurred,
// luminance-weighted copy, refined by the centroid around it.
glm::dvec3 findSunDirection(const Cubemap& cube);

// The sun of an image sky, for a scene whose sun.intensity or sun.colour is "auto", so
// that the sun and the sky's light are in balance. An HDR sky holds the sun's radiance:
// its irradiance is the excess over the surrounding sky (the median of the ring 6 to 10
// degrees out) summed over the texels within kSunRegionDegrees, its colour that excess's.
// An 8-bit sky clips the sun, so its irradiance cannot be read: it is taken as
// kClippedSunToSky times the sky's own irradiance on level ground (a clear day's ratio of
// direct to diffuse light), its colour the mean of the clipped region's.
inline constexpr double kSunRegionDegrees = 4.0;
inline constexpr double kClippedSunToSky = 4.0;
struct SunEstimate {
  glm::dvec3 colour{1.0};     // linear RGB, luminance 1
  double irradiance = 0.0;    // at normal incidence, as sun.intensity (radiance x steradians)
  bool measured = false;      // true: read from an HDR sun; false: the image clips it
  glm::dvec3 skyAround{0.0};  // the surrounding sky's radiance (the ring's median)
};
SunEstimate estimateSun(const Cubemap& cube, const glm::dvec3& sunDirection, const SH9& sh);

// An HDR sky less its sun: within kSunRegionDegrees of sunDirection, texels brighter than
// the surrounding sky (estimate.skyAround, from estimateSun on this cube) are set to it,
// so that a scene that lights with the measured sun does not count it twice (once as the
// sun, once in the image-based light).
void removeSun(Cubemap& cube, const glm::dvec3& sunDirection, const SunEstimate& estimate);

// --- Making cubemaps ---------------------------------------------------------------

// Reads a sky: a folder of six faces (px/nx/py/ny/pz/nz, posx/negx/..., or
// right/left/top/bottom/front/back, any image extension), one image in a layout
// recognised by its aspect (4:3 horizontal cross, 3:4 vertical cross, 1:6 vertical
// strip, 6:1 horizontal strip, 2:1 equirectangular), or six files given in GL order.
// 8-bit images are taken as sRGB and linearised; float images as linear. Faces larger
// than maxFaceSize are downsampled. Throws InputError naming the file.
Cubemap loadCubemap(const std::string& path, int maxFaceSize = 1024);
Cubemap loadCubemapFaces(const std::array<std::string, 6>& files, int maxFaceSize = 1024);
// Equirectangular (latitude-longitude) panorama to cube: the image's centre column looks
// north (world -z), its left edge south, and its top row straight up.
Cubemap cubemapFromEquirect(const Image& equirect, int faceSize);

// The closed-form gradient sky (zenith, horizon, ground), no sun disc.
Cubemap makeGradientSky(const glm::dvec3& zenith, const glm::dvec3& horizon,
                        const glm::dvec3& ground, int size);

// Single-scattering sky (Rayleigh + Mie; Nishita et al. 1993, as in Preetham-style
// daylight), sun disc excluded (the shader draws it), ground below the horizon lit by
// the sun and sky, with the layer of clouds (sky/clouds.h) if any. Radiance is scaled so
// that the sun's irradiance is sunIrradiance.
struct ProceduralSkyParams {
  glm::dvec3 sunDirection{0.4, 0.5, -0.6};  // towards the sun, world
  double sunIrradiance = 3.0;               // the scene's sun intensity
  double turbidity = 2.0;                   // aerosol amount, 1 = clean air (scales Mie)
  glm::dvec3 groundAlbedo{0.25, 0.23, 0.2};
  int size = 128;
  CloudsDesc clouds;  // none by default
};
Cubemap makeProceduralSky(const ProceduralSkyParams& p);

// A copy halved (box filter) until its faces are at most maxSize pixels.
Cubemap downsampleCubemap(const Cubemap& cube, int maxSize);
// The cube with factor times the texels a side, each the cube's cubic B-spline at its
// centre (the faces' edges joined through their neighbours): a smooth surface that the
// GPU's bilinear filter then magnifies, where a coarse cube magnified bilinearly alone
// draws a texel-sized staircase along every sharp edge (a cloud's). It blurs by about a
// source texel; constant and linear skies come back as they were.
Cubemap upsampleCubemapSmooth(const Cubemap& cube, int factor);

// Writes the six faces as FOLDER/{px,nx,py,ny,pz,nz}.EXT (exr: linear half; png: sRGB).
void writeCubemapFaces(const Cubemap& cube, const std::string& folder, const std::string& ext);

// The single-image layouts loadCubemap reads back to the same faces: a 4:3 horizontal
// cross (-X +Z +X -Z across the middle row, +Y above +Z, -Y below it; the empty cells
// black) and a 6:1 horizontal strip (+X -X +Y -Y +Z -Z).
Image cubemapToCross(const Cubemap& cube);
Image cubemapToStrip(const Cubemap& cube);
// An equirectangular panorama, width x width/2, in cubemapFromEquirect's orientation
// (centre column north, top row up), each pixel the mean of 2x2 bilinear taps.
Image cubemapToEquirect(const Cubemap& cube, int width);
// One sky image: exr as linear half, png as sRGB (8-bit).
void writeSkyImage(const Image& linear, const std::string& path);

uint64_t cubemapHash(const Cubemap& cube);

}  // namespace terra
