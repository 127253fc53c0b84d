#include "sky/clouds.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/parallel.h"
#include "sky/atmosphere.h"
#include "sky/sky_frame.h"

namespace terra {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEyeAltitudeMetres = 50.0;  // as the procedural sky's eye
// A cumulus's extinction at sky.clouds.density 1, 1/m (droplet clouds: 0.01 ... 0.1).
constexpr double kCumulusExtinctionPerMetre = 0.03;
constexpr double kCloudAlbedo = 0.99;  // water droplets barely absorb
// Clouds farther than this are not marched (they are within a few degrees of the horizon,
// behind most of the air's haze); they fade out over the last half of it.
constexpr double kMaxDistanceMetres = 60e3;
// The march's steps: about one per 1/25 of the layer's thickness along the view, within
// these bounds (the long grazing paths near the horizon are also the most hazed).
constexpr int kMinViewSteps = 16, kMaxViewSteps = 64;
constexpr int kSunSteps = 3;
constexpr int kScatteringOctaves = 4;
constexpr double kScatteringOctaveWeight = 0.65;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

constexpr int kOctaves = 5;

constexpr double kFbmNorm = 1.0 - 1.0 / (1 << kOctaves);  // the amplitudes' sum

// 3D simplex noise (Perlin 2001; in the form of Gustavson 2005, "Simplex noise
// demystified"): the sum over the four corners of the simplex around a point of a
// gradient from the twelve cube edges, each falling off as (0.6 - r^2)^4. Scalar, with
// a permutation table, it costs a third of glm::simplex, which the clouds' trace spent
// half its time in. Its largest value is 0.86; clamped to [-1, 1] all the same, the bound
// the fBm's early-out relies on.
class Simplex3 {
 public:
  Simplex3() {
    uint8_t p[256];
    for (int i = 0; i < 256; ++i) p[i] = uint8_t(i);
    uint32_t s = 0x9e3779b9u;  // a fixed shuffle: the sky is the same on every machine
    for (int i = 255; i > 0; --i) {
      s = s * 1664525u + 1013904223u;
      std::swap(p[i], p[(s >> 8) % uint32_t(i + 1)]);
    }
    for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
    for (int i = 0; i < 512; ++i) gradient_[i] = uint8_t(perm_[i] % 12);
  }

  float operator()(float x, float y, float z) const {
    // Gustavson's 32 gives a standard deviation of 0.425; this gives glm::simplex's, 0.373
    // (2 million points), so that the layer's thresholds keep the coverage they had.
    constexpr float kScale = 28.1f;
    constexpr float kSkew = 1.0f / 3.0f, kUnskew = 1.0f / 6.0f;
    const float s = (x + y + z) * kSkew;
    const int i = int(std::floor(x + s)), j = int(std::floor(y + s)), k = int(std::floor(z + s));
    const float t = float(i + j + k) * kUnskew;
    const float x0 = x - (float(i) - t), y0 = y - (float(j) - t), z0 = z - (float(k) - t);
    // Which of the six simplices of the skewed cube holds the point: its second and
    // third corners' offsets.
    int i1, j1, k1, i2, j2, k2;
    if (x0 >= y0) {
      if (y0 >= z0)
        i1 = 1, j1 = 0, k1 = 0, i2 = 1, j2 = 1, k2 = 0;
      else if (x0 >= z0)
        i1 = 1, j1 = 0, k1 = 0, i2 = 1, j2 = 0, k2 = 1;
      else
        i1 = 0, j1 = 0, k1 = 1, i2 = 1, j2 = 0, k2 = 1;
    } else {
      if (y0 < z0)
        i1 = 0, j1 = 0, k1 = 1, i2 = 0, j2 = 1, k2 = 1;
      else if (x0 < z0)
        i1 = 0, j1 = 1, k1 = 0, i2 = 0, j2 = 1, k2 = 1;
      else
        i1 = 0, j1 = 1, k1 = 0, i2 = 1, j2 = 1, k2 = 0;
    }
    const int ii = i & 255, jj = j & 255, kk = k & 255;
    const float n = corner(x0, y0, z0, ii, jj, kk) +
                    corner(x0 - float(i1) + kUnskew, y0 - float(j1) + kUnskew,
                           z0 - float(k1) + kUnskew, ii + i1, jj + j1, kk + k1) +
                    corner(x0 - float(i2) + 2 * kUnskew, y0 - float(j2) + 2 * kUnskew,
                           z0 - float(k2) + 2 * kUnskew, ii + i2, jj + j2, kk + k2) +
                    corner(x0 - 1 + 3 * kUnskew, y0 - 1 + 3 * kUnskew, z0 - 1 + 3 * kUnskew, ii + 1,
                           jj + 1, kk + 1);
    return std::clamp(kScale * n, -1.0f, 1.0f);
  }

 private:
  float corner(float x, float y, float z, int i, int j, int k) const {
    float t = 0.6f - x * x - y * y - z * z;
    if (t <= 0.0f) return 0.0f;
    // The twelve directions to the cube's edges' midpoints.
    static constexpr int8_t kEdges[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                                             {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                             {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
    const int8_t* g = kEdges[gradient_[i + perm_[j + perm_[k]]]];
    t *= t;
    return t * t * (float(g[0]) * x + float(g[1]) * y + float(g[2]) * z);
  }

  uint8_t perm_[512];
  uint8_t gradient_[512];
};

const Simplex3 kSimplex;

// Fractal simplex noise in about [-1, 1], summed an octave at a time up to any of
// kOctaves (the octaves not summed, too fine for the footprint, count as their mean, 0);
// octaves rotated against each other so that no axis shows.
struct Fbm {
  glm::vec3 p;
  double sum = 0.0, amplitude = 0.5;
  int octaves = 0;
  explicit Fbm(const glm::dvec3& at) : p(at) {}
  double to(int n) {
    for (; octaves < n; ++octaves) {
      sum += amplitude * double(kSimplex(p.x, p.y, p.z));
      p = glm::vec3(0.80f * p.x - 0.60f * p.z, p.y, 0.60f * p.x + 0.80f * p.z) * 2.03f +
          glm::vec3(17.1f, 3.7f, 9.3f);
      amplitude *= 0.5;
    }
    return sum / kFbmNorm;
  }
  // The most that the octaves not yet summed can add.
  double tail() const { return (2.0 * amplitude - 1.0 / (1 << kOctaves)) / kFbmNorm; }
};

// The density's shape, 0 ... 1: noise above a threshold that the coverage lowers and that
// rises towards the tops and the base, so that clouds have flat-ish bases and round tops.
// heightFraction is 0 at the base and 1 at the top. Empty space is told from the first
// octaves when the rest cannot lift it over the threshold.
double cloudShape(const CloudsDesc& c, double x, double z, double heightFraction, int octaves,
                  double sharpness = 4.0) {
  if (heightFraction <= 0.0 || heightFraction >= 1.0) return 0.0;
  const double profile =
      smoothstep(0.0, 0.12, heightFraction) * smoothstep(1.0, 0.35, heightFraction);
  const double threshold = (1.0 - c.coverage) + (1.0 - profile) * 0.6;
  constexpr double kSpread = 0.5 / 0.45;  // noise to the 0 ... 1 scale of the threshold
  Fbm noise(glm::dvec3(x + c.windOffsetMetres.x, heightFraction * c.thicknessMetres,
                       z + c.windOffsetMetres.y) /
            c.scaleMetres);
  for (int n = 1; n < octaves; ++n)
    if (0.5 + kSpread * (noise.to(n) + noise.tail()) <= threshold) return 0.0;
  return std::clamp((0.5 + kSpread * noise.to(octaves) - threshold) * sharpness, 0.0, 1.0);
}

// How many octaves a footprint of footprintMetres resolves (at least two).
int octavesFor(const CloudsDesc& c, double footprintMetres) {
  int n = 2;
  double wavelength = c.scaleMetres / (2.03 * 2.03);
  while (n < kOctaves && wavelength > 2.0 * footprintMetres) ++n, wavelength /= 2.03;
  return n;
}

double phaseHenyeyGreenstein(double cosTheta, double g) {
  const double d = 1.0 + g * g - 2.0 * g * cosTheta;
  return (1.0 - g * g) / (4.0 * kPi * d * std::sqrt(d));
}

// Distances along unit d from o to the sphere of radius r: false when it misses.
bool raySphere(const glm::dvec3& o, const glm::dvec3& d, double r, double& t0, double& t1) {
  const double b = glm::dot(o, d), c = glm::dot(o, o) - r * r, disc = b * b - c;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  t0 = -b - sq;
  t1 = -b + sq;
  return true;
}

glm::dvec3 airTransmittance(const glm::dvec2& depth, double turbidity) {
  using namespace atmosphere;
  const double mie = kMieScatteringPerTurbidity * turbidity * kMieExtinctionPerScattering;
  return glm::exp(-(kRayleighScattering * depth.x + glm::dvec3(mie * depth.y)));
}

}  // namespace

CloudShadowMap bakeCloudShadowMap(const CloudsDesc& c, const glm::dvec3& toSun,
                                  double skyRotationDeg, const glm::dvec2& centre,
                                  double sideMetres, int size) {
  CloudShadowMap map;
  map.size = size;
  map.transmittance.assign(size_t(size) * size, 1.0f);
  if (!c.any() || toSun.y <= 0.0) return map;
  const double sinElevation = std::max(toSun.y, kCloudShadowMinSunSine);
  const glm::dvec2 drift = glm::dvec2(toSun.x, toSun.z) / sinElevation;  // per metre up
  const SkyTurn turn(skyRotationDeg);  // the clouds' pattern turns with the sky
  const double texel = sideMetres / size;
  const int octaves = octavesFor(c, texel);
  // Midpoint steps through the layer, about one per sixteenth of the largest clouds'
  // size along the path (a low sun's path is long), 8 to 32 of them.
  const double pathMetres = c.thicknessMetres / sinElevation;
  const int kSteps = std::clamp(int(std::ceil(pathMetres * 16.0 / c.scaleMetres)), 8, 32);
  const double stepUp = c.thicknessMetres / kSteps;
  const double opticalPerStep = c.density * kCumulusExtinctionPerMetre * stepUp / sinElevation;
  parallelRows(size, [&](int row) {
    std::mt19937 rng(uint32_t(row) * 2654435761u + 1u);  // per row: the same on any threads
    const double z = centre.y + (row + 0.5) * texel - 0.5 * sideMetres;
    for (int col = 0; col < size; ++col) {
      const double x = centre.x + (col + 0.5) * texel - 0.5 * sideMetres;
      // A cloud's edge is sharp in height: one step of 125 m through a cumulus is an
      // optical depth of 3.75, so a fixed comb of steps would quantize the transmittance
      // there. A jitter per texel (stratified) keeps each texel unbiased; the shader's
      // filtering averages neighbours.
      const double jitter = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      double depth = 0.0;
      for (int k = 0; k < kSteps; ++k) {
        const double up = (k + jitter) * stepUp;
        const glm::dvec2 q = glm::dvec2(x, z) + drift * up;
        const glm::dvec3 inSky = turn.skyFromWorld({q.x, 0.0, q.y});
        depth += cloudShape(c, inSky.x, inSky.z, up / c.thicknessMetres, octaves);
      }
      map.transmittance[size_t(row) * size + col] = float(std::exp(-depth * opticalPerStep));
    }
  });
  return map;
}

double cloudExtinctionPerMetre(const CloudsDesc& c, double x, double z, double heightMetres) {
  if (!c.any()) return 0.0;
  const double f = (heightMetres - c.altitudeMetres) / c.thicknessMetres;
  return cloudShape(c, x, z, f, kOctaves) * c.density * kCumulusExtinctionPerMetre;
}

CloudSample traceClouds(const CloudsDesc& c, const CloudLighting& light, const glm::dvec3& d,
                        double jitter, double texelRadians) {
  using namespace atmosphere;
  CloudSample s;
  if (!c.any() || d.y <= 0.0) return s;
  const glm::dvec3 eye(0.0, kPlanetRadiusMetres + kEyeAltitudeMetres, 0.0);
  const double base = kPlanetRadiusMetres + c.altitudeMetres;
  const double top = base + c.thicknessMetres;
  double unused = 0.0, tBase = 0.0, tTop = 0.0;
  // The eye is below the layer, inside both spheres: their far roots are the way out.
  if (!raySphere(eye, d, base, unused, tBase) || !raySphere(eye, d, top, unused, tTop)) return s;
  tBase = std::max(tBase, 0.0);
  if (tBase >= kMaxDistanceMetres) return s;
  const double tEnd = std::min(tTop, kMaxDistanceMetres);

  // The air in front of the layer (midpoint rule), and the sun's colour at the layer.
  glm::dvec2 depth(0.0);
  const int airSteps = 6;
  for (int i = 0; i < airSteps; ++i) {
    const double h = glm::length(eye + d * (tBase * (i + 0.5) / airSteps)) - kPlanetRadiusMetres;
    depth += glm::dvec2(std::exp(-h / kRayleighScaleHeightMetres),
                        std::exp(-h / kMieScaleHeightMetres)) *
             (tBase / airSteps);
  }
  s.airTransmittance = airTransmittance(depth, light.turbidity);
  const glm::dvec3 entry = eye + d * tBase;
  glm::dvec2 sunDepth;
  const glm::dvec3 sun = glm::normalize(light.sunDirection);
  const glm::dvec3 sunAtLayer =
      opticalDepthToSpace(entry, sun, 8, sunDepth)
          ? light.sunIrradiance * airTransmittance(sunDepth, light.turbidity)
          : glm::dvec3(0.0);

  const double cosTheta = glm::dot(d, sun);
  const int steps = std::clamp(int(std::ceil((tEnd - tBase) * 25.0 / c.thicknessMetres)),
                               kMinViewSteps, kMaxViewSteps);
  const double dt = (tEnd - tBase) / steps;
  const double sunStep = c.thicknessMetres / kSunSteps;
  double transmittance = 1.0;
  glm::dvec3 radiance(0.0);
  for (int i = 0; i < steps && transmittance > 0.003; ++i) {
    const double t = tBase + dt * (i + jitter);
    const glm::dvec3 q = eye + d * t;
    const double h = glm::length(q) - kPlanetRadiusMetres;
    const double f = (h - c.altitudeMetres) / c.thicknessMetres;
    const double fade = smoothstep(kMaxDistanceMetres, 0.5 * kMaxDistanceMetres, t);
    // A texel's footprint on the layer grows as the view grazes it. Detail finer than it is
    // left out, and the clouds' edges soften, so that distant ones blur rather than alias.
    const double footprint = t * texelRadians / std::max(d.y, 0.05);
    const double sigma = cloudShape(c, q.x, q.z, f, octavesFor(c, footprint),
                                    4.0 / (1.0 + 4.0 * footprint / c.scaleMetres)) *
                         c.density * kCumulusExtinctionPerMetre * fade;
    if (sigma <= 0.0) continue;
    // Optical depth towards the sun through the layer, in a few growing steps.
    double tauSun = 0.0;
    for (int k = 0; k < kSunSteps; ++k) {
      const glm::dvec3 p = q + sun * (sunStep * (k + 0.5));
      const double fp = (glm::length(p) - base) / c.thicknessMetres;
      tauSun += cloudShape(c, p.x, p.z, fp, 2) * sunStep;
    }
    tauSun *= c.density * kCumulusExtinctionPerMetre;
    // Multiple scattering as octaves of ever weaker, wider and less attenuated single
    // scattering (Wrenninge et al.'s a = c = 1/2; b, the weight, set so that a thick
    // cloud's sunlit side reflects about three quarters of the light, as measured ones do).
    double sunScatter = 0.0, weight = 1.0, attenuation = 1.0, eccentricity = 1.0;
    for (int o = 0; o < kScatteringOctaves; ++o) {
      const double phase = 0.8 * phaseHenyeyGreenstein(cosTheta, 0.6 * eccentricity) +
                           0.2 * phaseHenyeyGreenstein(cosTheta, -0.25 * eccentricity);
      sunScatter += weight * std::exp(-tauSun * attenuation) * phase;
      weight *= kScatteringOctaveWeight, attenuation *= 0.5, eccentricity *= 0.5;
    }
    // Sky light from above on the tops, ground light from below on the bases.
    const glm::dvec3 ambient = light.skyRadiance * (0.3 + 0.7 * f) + light.groundRadiance * 0.3;
    const glm::dvec3 scattering = kCloudAlbedo * (sunAtLayer * sunScatter + ambient);
    // Hillaire's step: the in-scattering integrated over the step's own extinction.
    const double stepT = std::exp(-sigma * dt);
    radiance += transmittance * scattering * (1.0 - stepT);
    transmittance *= stepT;
  }
  s.radiance = radiance;
  s.transmittance = transmittance;
  return s;
}

glm::dvec3 compositeClouds(const glm::dvec3& clearSky, const CloudSample& s) {
  // The air in front hazes the layer towards the clear sky's colour; where the layer lets
  // light through, the clear sky behind shows.
  return clearSky * (1.0 - s.airTransmittance * (1.0 - s.transmittance)) +
         s.airTransmittance * s.radiance;
}

}  // namespace terra
