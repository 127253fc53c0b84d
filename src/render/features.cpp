#include "render/features.h"

#include <cctype>

#include "render/adaptive.h"
#include "scene/enums.h"
#include "terrain/scatter.h"

namespace terra {

namespace {
struct FeatureName {
  FeatureMask bit;
  const char* define;
};
constexpr FeatureName kNames[] = {
    {kFeatureShadows, "HAS_SHADOWS"},
    {kFeatureFog, "HAS_FOG"},
    {kFeatureColourMap, "HAS_COLOUR_MAP"},
    {kFeatureMaterialTextures, "HAS_MATERIAL_TEXTURES"},
    {kFeatureSdf, "HAS_SDF"},
    {kFeatureAo, "HAS_AO"},
    {kFeatureLights, "HAS_LIGHTS"},
    {kFeatureAov, "HAS_AOV"},
    {kMethodCone, "METHOD_CONE"},
    {kMethodPom, "METHOD_POM"},
    {kMethodLinear, "METHOD_LINEAR"},
    {kMethodMaxMip, "METHOD_MAXMIP"},
    {kMethodRelaxed, "METHOD_RELAXED"},
    {kMethodRelaxedBinary, "METHOD_RELAXED_BINARY"},
    {kFeatureWater, "HAS_WATER"},
    {kFeatureSkirt, "HAS_SKIRT"},
    {kDebugNoObjectBounds, "NO_OBJECT_BOUNDS"},
    {kDebugNan, "DEBUG_NAN"},
    {kFeatureAerialPerspective, "HAS_AERIAL_PERSPECTIVE"},
    {kFeatureAdaptive, "HAS_ADAPTIVE"},
    {kFeatureDetail, "HAS_DETAIL"},
    {kFeatureShadowMap, "HAS_SHADOW_MAP"},
    {kFeatureClampEdge, "HAS_CLAMP_EDGE"},
    {kFeatureScatter, "HAS_SCATTER"},
    {kFeatureCloudShadows, "HAS_CLOUD_SHADOWS"},
    {kDebugUberShader, "UBER_SHADER"},
    {kFeatureRepetition, "HAS_REPETITION"},
    {kFeatureScatterTable, "HAS_SCATTER_TABLE"},
};
}  // namespace

FeatureMask featuresFor(const Scene& s) {
  FeatureMask m = 0;
  if (s.sun.shadows && s.sun.intensity > 0.0) m |= kFeatureShadows;
  if (s.fog.densityPerMetre > 0.0) m |= kFeatureFog;
  if (usesMaterialTextures(s)) m |= kFeatureMaterialTextures;
  if (!s.terrain.colourMap.empty() && !s.terrain.albedo && s.terrain.colourMapWeight > 0.0)
    m |= kFeatureColourMap;
  if (s.terrain.waterLevelMetres) m |= kFeatureWater;
  if (s.terrain.edge == TerrainEdge::Skirt) m |= kFeatureSkirt;
  if (s.terrain.edge == TerrainEdge::Clamp) m |= kFeatureClampEdge;
  for (const ScatterLayerDesc& l : s.terrain.scatter)
    if (l.density > 0.0 && s.terrain.scatterDistanceMetres > 0.0) m |= kFeatureScatter;
  if (s.atmosphere.aerialPerspective && s.atmosphere.density > 0.0) m |= kFeatureAerialPerspective;
  if (!s.objects.empty()) m |= kFeatureSdf;
  for (const SdfObjectDesc& o : s.objects) {
    m |= shapeFeature(o.type);
    if (o.repeated()) m |= kFeatureRepetition;
  }
  if (s.render.ao) m |= kFeatureAo;
  if (!s.lights.empty()) m |= kFeatureLights;
  if (s.terrain.materials.detail > 0.0 && !s.terrain.albedo) m |= kFeatureDetail;
  if (s.sky.type == SkyType::Procedural && s.sky.clouds.any() && s.sky.clouds.shadows &&
      s.sun.intensity > 0.0)
    m |= kFeatureCloudShadows;
  // Only when some pixel could stop: a budget within the minimum is rendered in full.
  if ((s.render.noiseThreshold > 0.0 &&
       s.render.spp > AdaptiveSampler::minimumSamples(s.render.spp)) ||
      (s.render.aaContrast > 0.0 && s.render.spp > 1))
    m |= kFeatureAdaptive;
  if (s.render.aovs & (aovBit(Aov::N) | aovBit(Aov::Id) | aovBit(Aov::Albedo))) m |= kFeatureAov;
  if (!s.render.objectBounds) m |= kDebugNoObjectBounds;
  if (s.render.debugNan) m |= kDebugNan;
  // The map serves the sun's shadow alone: a profile that compiles the shadows out
  // removes it too.
  if (s.sun.shadowMethod == ShadowMethod::Map && (m & ~s.render.disabledFeatures & kFeatureShadows))
    m |= kFeatureShadowMap;
  if ((m & kFeatureScatter) && scatterTableFits(s.terrain)) m |= kFeatureScatterTable;
  m &= ~s.render.disabledFeatures;
  if (!(m & kFeatureSdf)) m &= ~kObjectCodeFeatures;
  if (!(m & kFeatureScatter)) m &= ~kFeatureScatterTable;
  switch (s.render.method) {
    case MarchMethod::Cone:
      m |= kMethodCone;
      break;
    case MarchMethod::Pom:
      m |= kMethodPom;
      break;
    case MarchMethod::Linear:
      m |= kMethodLinear;
      break;
    case MarchMethod::MaxMip:
      m |= kMethodMaxMip;
      break;
    case MarchMethod::Relaxed:
      m |= kMethodRelaxed;
      break;
    case MarchMethod::RelaxedBinary:
      m |= kMethodRelaxedBinary;
      break;
    case MarchMethod::Auto:  // no program marches with it: the renderer resolves it first
      break;
  }
  return m;
}

FeatureMask programFeatures(const Scene& s) {
  const FeatureMask m = featuresFor(s);
  if (!s.render.uberShader) return m;
  FeatureMask uber = (m & ~kUberFeatures & ~kObjectCodeFeatures) |
                     (kUberFeatures & ~s.render.disabledFeatures) | kDebugUberShader;
  if (uber & kFeatureSdf) uber |= kObjectCodeFeatures & ~s.render.disabledFeatures;
  return uber;
}

std::vector<std::string> featureDefines(FeatureMask mask) {
  const bool uber = (mask & kDebugUberShader) != 0;
  std::vector<std::string> out;
  for (const auto& f : kNames)
    if (mask & f.bit) out.push_back(std::string(f.define) + " 1");
  for (int t = 0; t < ids::kSdfTypeCount; ++t) {
    if (!(mask & shapeFeature(SdfType(t)))) continue;
    std::string define = std::string("HAS_SDF_") + enumName(SdfType(t));
    for (char& c : define) c = char(std::toupper(static_cast<unsigned char>(c)));
    out.push_back(define + " 1");
  }
  for (const auto& f : kNames) {
    if (!(f.bit & kUberFeatures)) continue;
    const std::string on = "ON_" + std::string(f.define).substr(4);  // HAS_X -> ON_X
    if (uber && (mask & f.bit))
      out.push_back(on + " ((frameFeatures.x & " + std::to_string(f.bit) + "u) != 0u)");
    else
      out.push_back(on + ((mask & f.bit) ? " true" : " false"));
  }
  return out;
}

}  // namespace terra
