#include "render/frame_setup.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/ids.h"
#include "render/features.h"
#include "render/terrain_asset.h"
#include "sdf/sdf_scene.h"
#include "sky/atmosphere.h"
#include "sky/clouds.h"
#include "terrain/max_mip.h"
#include "terrain/scatter.h"

namespace terra {

glm::dvec2 sampleJitter(int k) {
  if (k == 0) return {0.5, 0.5};
  const double a1 = 0.7548776662466927,
               a2 = 0.5698402909980532;  // 1/g, 1/g^2, g the plastic number
  return {std::fmod(0.5 + a1 * k, 1.0), std::fmod(0.5 + a2 * k, 1.0)};
}

int marchBudget(const Scene& s, const Heightfield& hf) {
  if (s.render.steps > 0) return s.render.steps;
  const int hierarchy =
      2 * (hf.cellsX() + hf.cellsZ()) + 2 * (maxMipTopLevel(hf.cellsX(), hf.cellsZ()) + 1) + 16;
  TM_CHECK_MSG(s.render.method != MarchMethod::Auto, "resolve render.method before the budget");
  switch (s.render.method) {
    case MarchMethod::Pom:
      return 256;
    case MarchMethod::Linear:
      return 1024;
    case MarchMethod::MaxMip:
      return hierarchy;
    case MarchMethod::Cone:
      return ids::kConeStepsBeforeHierarchy + hierarchy;
    case MarchMethod::Auto:  // checked above
      break;
    case MarchMethod::RelaxedBinary:
      return 2 * (hf.cellsX() + hf.cellsZ()) + 16;
    case MarchMethod::Relaxed:
      return 4 * (hf.cellsX() + hf.cellsZ()) + 16;
  }
  return 256;
}

CloudShadowSquare cloudShadowSquare(const Scene& s, const TerrainFrame& f) {
  CloudShadowSquare sq;
  sq.centre = 0.5 * (glm::dvec2(f.boxMin.x, f.boxMin.z) + glm::dvec2(f.boxMax.x, f.boxMax.z));
  const double diagonal = glm::length(glm::dvec2(f.boxMax.x - f.boxMin.x, f.boxMax.z - f.boxMin.z));
  sq.sideMetres = std::max(2.0 * diagonal, 4.0 * s.sky.clouds.scaleMetres);
  sq.texels = 256;
  return sq;
}

FrameUniforms makeFrameUniforms(const Scene& s, const CameraBasis& cam, const Heightfield& hf,
                                const TerrainFrame& f, int width, int height, int sampleIndex,
                                const PixelGrid& grid) {
  FrameUniforms u{};
  const double aspect = double(width) / double(height);
  const glm::dvec3 eye = cam.position;
  u.camRight = glm::vec4(glm::vec3(cam.right), float(cam.tanHalfFovY * aspect));
  u.camUp = glm::vec4(glm::vec3(cam.up), float(cam.tanHalfFovY));
  u.camForward = glm::vec4(glm::vec3(cam.forward), float(eye.y));
  const glm::dvec2 jitter = sampleJitter(sampleIndex);
  u.viewport = glm::vec4(float(width), float(height), float(jitter.x), float(jitter.y));
  u.pixelGrid = glm::vec4(float(grid.stride), float(grid.offset.x), float(grid.offset.y), 0.0f);

  u.terrainMin = glm::vec4(glm::vec3(f.boxMin - eye), float(f.lo - eye.y));
  u.terrainMax = glm::vec4(glm::vec3(f.boxMax - eye), float(f.heightScale));
  u.terrainGrid = glm::vec4(float(f.minCorner.x - eye.x), float(f.minCorner.y - eye.z),
                            float(f.cellMetres.x), float(f.cellMetres.y));
  // Cone ratios are baked in cells per unit sample value; converting to metres per metre
  // with the smaller cell side keeps the cone conservative on non-square cells.
  const double minCell = std::min(f.cellMetres.x, f.cellMetres.y);
  const double coneScale = f.heightScale > 0.0 ? minCell / f.heightScale : 1e20;
  u.terrainCone =
      glm::vec4(float(std::min(coneScale, 1e20)), 1.0f, float(s.render.binarySteps), 0.0f);
  u.terrainSize = glm::ivec4(hf.width, hf.height, hf.cellsX(), hf.cellsZ());
  u.terrainLevels = glm::ivec4(maxMipTopLevel(hf.cellsX(), hf.cellsZ()), 0, 0, 0);
  const int budget = marchBudget(s, hf);
  u.march = glm::ivec4(budget, sampleIndex, budget, s.render.maxDepth);

  const double cosRadius = std::cos(glm::radians(kSunAngularRadiusDeg));
  const double solidAngle = 2.0 * std::numbers::pi * (1.0 - cosRadius);
  u.sunDirection = glm::vec4(glm::vec3(s.sun.direction), float(cosRadius));
  const glm::dvec3 sunTint = s.sun.throughAtmosphere
                                 ? sunTransmittance(s.sun.direction, s.sky.turbidity)
                                 : glm::dvec3(1.0);
  u.sunRadiance =
      glm::vec4(glm::vec3(s.sun.colour * s.sun.intensity * sunTint), float(1.0 / solidAngle));
  // The log of the density at the camera's height, a * exp(-b * y) with y the eye's world
  // height: the density itself under- or overflows float a few hundred metres from 0
  // with a falloff of a few metres (fog.glsl works in logarithms).
  const double b = 1.0 / s.fog.heightFalloffMetres;
  const double logDensity = s.fog.densityPerMetre > 0.0 ? std::log(s.fog.densityPerMetre) : -1e30;
  u.fogParams = glm::vec4(float(std::max(logDensity - b * eye.y, -1e30)), float(b), 0.0f, 0.0f);
  u.fogColour = glm::vec4(glm::vec3(s.fog.colour), 0.0f);
  // Texture coordinates are world position / tile size; the camera's part is reduced
  // modulo a whole number of tiles in double, so that float keeps its precision far
  // from the origin.
  const double tile = s.terrain.textureScaleMetres, period = ids::kMaterialFrameTiles * tile;
  const glm::dvec3 eyeMod = glm::mod(eye, glm::dvec3(period));
  u.materialFrame = glm::vec4(float(1.0 / tile), float(eyeMod.x), float(eyeMod.y), float(eyeMod.z));
  // A point-like sun (radius 0) gives hard shadows: k large enough that the penumbra is
  // below a pixel.
  const double tanRadius = std::tan(glm::radians(s.sun.shadowAngularRadiusDeg));
  u.shadowParams = glm::vec4(float(tanRadius > 1e-4 ? 1.0 / tanRadius : 1e4), 0.0f, 0.0f, 0.0f);
  u.terrainAlbedo =
      s.terrain.albedo ? glm::vec4(glm::vec3(*s.terrain.albedo), 1.0f) : glm::vec4(0.0f);
  const MaterialRules& rules = s.terrain.materials;
  u.materialRules = glm::vec4(float(rules.snowLine), float(rules.strata), float(rules.wetness),
                              float(rules.scree));
  u.terrainLayers = glm::vec4(float(s.terrain.colourMapWeight), float(rules.detail),
                              float(rules.colourVariation), 0.0f);
  // The trees' cells are numbered in world metres, so they stay put as the eye moves;
  // the eye's cell is split off in double, so float keeps their positions' precision.
  u.scatterCount = glm::ivec4(int(s.terrain.scatter.size()), 0, 0, 0);
  double highestCrown = 0.0;
  for (size_t i = 0; i < s.terrain.scatter.size(); ++i) {
    const ScatterLayerDesc& l = s.terrain.scatter[i];
    // A crown reaches its height over its foot, and on a slope its side hangs over ground
    // lower than its foot: by the slope over the crown's radius, which the layer's
    // maximum slope (plus a margin, for ground that steepens beyond the foot) bounds.
    const double largest = 1.0 + l.variation;
    highestCrown = std::max(highestCrown, l.heightMetres * largest +
                                              (l.maxSlope + 1.0) * 0.5 * l.crownWidth() * largest);
    u.scatterShape[i] = glm::vec4(float(l.spacingMetres), float(l.density), float(l.heightMetres),
                                  float(l.crownWidth()));
    u.scatterLook[i] = glm::vec4(glm::vec3(l.colour), float(l.variation));
    u.scatterGround[i] = glm::vec4(float(l.maxSlope), float(l.altitudeMetres.x - eye.y),
                                   float(l.altitudeMetres.y - eye.y), float(int(l.kind)));
    const glm::dvec2 cell = glm::floor(glm::dvec2(eye.x, eye.z) / l.spacingMetres);
    u.scatterEyeCell[i] = glm::ivec4(int(cell.x), int(cell.y), l.seed, 0);
    u.scatterEyeOffset[i] =
        glm::vec4(glm::vec2(glm::dvec2(eye.x, eye.z) - cell * l.spacingMetres), 0.0f, 0.0f);
    glm::ivec2 origin;
    const glm::ivec2 cells = scatterTableCells(l, f, hf, &origin);
    u.scatterTable[i] = glm::ivec4(glm::ivec2(cell) - origin, cells);
  }
  u.scatterView =
      glm::vec4(float(s.terrain.scatterDistanceMetres), float(highestCrown), 0.0f, 0.0f);
  // The uber program's switches are all in the lower half (kUberFeatures).
  u.frameFeatures = glm::uvec4(uint32_t(featuresFor(s) & kUberFeatures), 0u, 0u, 0u);
  {
    const CloudShadowSquare sq = cloudShadowSquare(s, f);
    const CloudsDesc& c = s.sky.clouds;
    const glm::dvec2 low = sq.centre - 0.5 * sq.sideMetres - glm::dvec2(eye.x, eye.z);
    u.cloudShadowFrame = glm::vec4(float(low.x), float(low.y), float(1.0 / sq.sideMetres),
                                   float(c.altitudeMetres - eye.y));
    const double footprintPerMetre = 2.0 * cam.tanHalfFovY / height;
    u.cloudShadowLayer = glm::vec4(float(c.thicknessMetres), float(kCloudShadowMinSunSine),
                                   float(footprintPerMetre * sq.texels / sq.sideMetres), 0.0f);
  }
  // Without water the plane lies far below everything (a ray never reaches it).
  const double waterY = s.terrain.waterLevelMetres ? *s.terrain.waterLevelMetres - eye.y : -1e30;
  u.waterLevel = glm::vec4(float(waterY), glm::vec3(s.terrain.waterAbsorptionPerMetre));
  u.waterColour = glm::vec4(glm::vec3(s.terrain.waterColour), float(s.terrain.waveStrength));
  {
    using namespace atmosphere;
    const double density = s.atmosphere.density;
    const double mie = kMieScatteringPerTurbidity * s.sky.turbidity * kMieExtinctionPerScattering;
    u.airScattering = glm::vec4(glm::vec3(kRayleighScattering * density), float(mie * density));
    u.airHeights = glm::vec4(
        float(-eye.y / kRayleighScaleHeightMetres), float(1.0 / kRayleighScaleHeightMetres),
        float(-eye.y / kMieScaleHeightMetres), float(1.0 / kMieScaleHeightMetres));
  }
  return u;
}

ObjectUniforms makeObjectUniforms(const Scene& s, const CameraBasis& cam) {
  ObjectUniforms u{};
  const std::vector<SdfGroup> groups = sdfGroups(s.objects);
  TM_CHECK(s.objects.size() <= kMaxSdfObjects);
  u.count = glm::ivec4(int(s.objects.size()), int(groups.size()), 0, 0);
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const SdfGroup& g : groups) lo = glm::min(lo, g.boxMin), hi = glm::max(hi, g.boxMax);
  u.sceneBoxMin = glm::vec4(glm::vec3(lo - cam.position), 0.0f);
  u.sceneBoxMax = glm::vec4(glm::vec3(hi - cam.position), 0.0f);
  for (size_t g = 0; g < groups.size(); ++g) {
    u.groupBoxMin[g] = glm::vec4(glm::vec3(groups[g].boxMin - cam.position), 0.0f);
    u.groupBoxMax[g] = glm::vec4(glm::vec3(groups[g].boxMax - cam.position), 0.0f);
    u.groupRange[g] = glm::ivec4(groups[g].first, groups[g].end, 0, 0);
  }
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const SdfObjectDesc& o = s.objects[i];
    SdfObjectUniform& g = u.objects[i];
    g.positionScale = glm::vec4(glm::vec3(o.position - cam.position), float(o.scale));
    const glm::dmat3 r = objectLocalFromWorld(o);
    for (int row = 0; row < 3; ++row)
      g.localFromWorld[row] = glm::vec4(float(r[0][row]), float(r[1][row]), float(r[2][row]), 0.0f);
    g.shape = glm::vec4(shaderShapeParams(o));
    g.halfSize = glm::vec4(glm::vec3(o.size * 0.5), 0.0f);
    g.ids = glm::ivec4(int(o.type), int(o.op), o.material, 0);
    g.blendBound = glm::vec4(float(o.blendMetres), float(objectBoundRadius(o)), 0.0f, 0.0f);
    g.repeatSpacing = glm::vec4(glm::vec3(o.repeatSpacingMetres), 0.0f);
    g.repeatCount = glm::vec4(glm::vec3(o.repeatCount), o.repeated() ? 1.0f : 0.0f);
    g.localBound = glm::vec4(glm::vec3(objectLocalHalfExtent(o)), 0.0f);
    g.copyExtent = glm::vec4(glm::vec3(objectExtentMetres(o)), 0.0f);
  }
  for (size_t i = 0; i < s.materials.size() && i < size_t(kMaxSdfMaterials); ++i) {
    const MaterialDesc& m = s.materials[i];
    u.materialAlbedo[i] =
        glm::vec4(glm::vec3(m.albedo), float(m.type == MaterialType::Glass ? m.ior : m.roughness));
    u.materialEmission[i] = glm::vec4(glm::vec3(m.emission), 0.0f);
    u.materialIds[i] = glm::ivec4(int(m.type), int(m.texture), 0, 0);
    u.materialTexture[i] = glm::vec4(float(1.0 / m.textureTileMetres), 0.0f, 0.0f, 0.0f);
  }
  return u;
}

LightUniforms makeLightUniforms(const Scene& s, const CameraBasis& cam) {
  LightUniforms u{};
  TM_CHECK(s.lights.size() <= kMaxLights);
  u.count = glm::ivec4(int(s.lights.size()), 0, 0, 0);
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const LightDesc& l = s.lights[i];
    u.positionRange[i] = glm::vec4(glm::vec3(l.position - cam.position), float(l.effectiveRange()));
    u.intensity[i] = glm::vec4(glm::vec3(l.colour * l.intensity), float(l.radiusMetres));
    if (l.type == LightType::Spot) {
      const double cosOuter = std::cos(glm::radians(l.outerAngleDeg));
      const double cosInner = std::cos(glm::radians(l.innerAngleDeg));
      const double scale = 1.0 / std::max(cosInner - cosOuter, 1e-4);
      u.spotDirection[i] = glm::vec4(glm::vec3(l.direction), 0.0f);
      u.spotScaleOffset[i] = glm::vec4(float(scale), float(-cosOuter * scale), 0.0f, 0.0f);
    } else {
      u.spotDirection[i] = glm::vec4(0.0f, -1.0f, 0.0f, 0.0f);
      u.spotScaleOffset[i] = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
    }
  }
  return u;
}

}  // namespace terra
