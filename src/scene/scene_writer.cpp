// The scene as JSON: what the viewer writes when it saves a shot. parseScene reads it
// back to the same Scene (paths absolute, positions as placed).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "scene/enums.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace terra {

namespace {

json v3(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}
json v2(const glm::dvec2& v) {
  return json::array({v.x, v.y});
}
std::string absPath(const std::string& p) {
  return p.empty() ? p : fs::absolute(p).lexically_normal().string();
}

json cameraJson(const CameraDesc& c) {
  json j = {{"position", v3(c.position)}, {"fov", c.fovYDeg}};
  if (c.hasLookAt) {
    j["look_at"] = v3(c.lookAt);
  } else {
    j["yaw"] = c.yawDeg;
    j["pitch"] = c.pitchDeg;
  }
  if (!c.path.empty()) {
    json keys = json::array();
    for (const CameraKey& k : c.path)
      keys.push_back(
          {{"time", k.timeSeconds}, {"position", v3(k.position)}, {"look_at", v3(k.lookAt)}});
    j["path"] = keys;
    j["time"] = c.timeSeconds;
  }
  return j;
}

json terrainJson(const TerrainDesc& t) {
  json j;
  if (!t.heightmap.empty()) j["heightmap"] = absPath(t.heightmap);
  // Left out when not given, so that a DEM keeps its own extent and metres on reading back.
  if (t.sizeGiven) j["size"] = v2(t.sizeMetres);
  j["centre"] = v2(t.centreMetres);
  if (t.heightRangeGiven) j["height_range"] = v2(t.heightRangeMetres);
  if (t.raw.size != glm::ivec2(0)) j["raw_size"] = {t.raw.size.x, t.raw.size.y};
  j["raw_byte_order"] = enumName(t.raw.byteOrder);
  if (t.albedo) j["albedo"] = v3(*t.albedo);
  j["texture_scale"] = t.textureScaleMetres;
  j["edge"] = enumName(t.edge);
  j["materials"] = {{"snow_line", t.materials.snowLine},
                    {"strata", t.materials.strata},
                    {"wetness", t.materials.wetness},
                    {"scree", t.materials.scree},
                    {"colour_variation", t.materials.colourVariation},
                    {"detail", t.materials.detail}};
  j["rock_texture"] = absPath(t.materialTextures[0]);
  j["grass_texture"] = absPath(t.materialTextures[1]);
  j["snow_texture"] = absPath(t.materialTextures[2]);
  if (!t.colourMap.empty()) j["colour_map"] = absPath(t.colourMap);
  j["colour_map_weight"] = t.colourMapWeight;
  if (t.waterLevelMetres) j["water_level"] = *t.waterLevelMetres;
  j["water_absorption"] = v3(t.waterAbsorptionPerMetre);
  j["water_colour"] = v3(t.waterColour);
  j["water_waves"] = t.waveStrength;
  j["scatter_distance"] = t.scatterDistanceMetres;
  json layers = json::array();
  for (const ScatterLayerDesc& l : t.scatter)
    layers.push_back({{"kind", enumName(l.kind)},
                      {"spacing", l.spacingMetres},
                      {"density", l.density},
                      {"height", l.heightMetres},
                      {"crown_width", l.crownWidthMetres},
                      {"variation", l.variation},
                      {"colour", v3(l.colour)},
                      {"seed", l.seed},
                      {"max_slope", l.maxSlope},
                      {"altitude", {l.altitudeMetres.x, l.altitudeMetres.y}}});
  j["scatter"] = layers;
  return j;
}

json sunJson(const SunDesc& s) {
  return {{"direction", v3(s.direction)},
          {"colour", v3(s.colour)},
          {"intensity", s.intensity},
          {"shadows", s.shadows},
          {"shadow_method", enumName(s.shadowMethod)},
          {"through_atmosphere", s.throughAtmosphere},
          {"shadow_softness", s.shadowAngularRadiusDeg}};
}

json skyJson(const SkyDesc& sky) {
  json k;
  k["type"] = enumName(sky.type);
  if (!sky.cubemap.empty()) k["cubemap"] = absPath(sky.cubemap);
  if (!sky.faces[0].empty()) {
    k["faces"] = json::array();
    for (const auto& f : sky.faces) k["faces"].push_back(absPath(f));
  }
  k["rotation"] = sky.rotationDeg;
  k["max_face_size"] = sky.maxFaceSize;
  k["resolution"] = sky.resolution;
  k["turbidity"] = sky.turbidity;
  const CloudsDesc& c = sky.clouds;
  k["clouds"] = {{"coverage", c.coverage},
                 {"altitude", c.altitudeMetres},
                 {"thickness", c.thicknessMetres},
                 {"scale", c.scaleMetres},
                 {"density", c.density},
                 {"wind_offset", {c.windOffsetMetres.x, c.windOffsetMetres.y}},
                 {"shadows", c.shadows}};
  if (sky.sunDisc) k["sun_disc"] = *sky.sunDisc;
  k["zenith"] = v3(sky.zenith);
  k["horizon"] = v3(sky.horizon);
  k["ground"] = v3(sky.ground);
  k["intensity"] = sky.intensity;
  return k;
}

json aovNames(AovMask mask) {
  json names = json::array();
  for (int i = 0; i < kAovCount; ++i)
    if (mask & aovBit(Aov(i))) names.push_back(enumName(Aov(i)));
  return names;
}

json renderJson(const RenderDesc& r) {
  return {{"width", r.width},
          {"height", r.height},
          {"spp", r.spp},
          {"first_sample", r.firstSample},
          {"noise_threshold", r.noiseThreshold},
          {"aa_contrast", r.aaContrast},
          {"method", enumName(r.method)},
          {"steps", r.steps},
          {"binary_steps", r.binarySteps},
          {"exposure", r.exposure},
          {"tonemap", enumName(r.toneMap)},
          {"auto_exposure", r.autoExposure},
          {"tile", r.tileSize},
          {"anisotropy", r.anisotropy},
          {"max_depth", r.maxDepth},
          {"ao", r.ao},
          {"object_bounds", r.objectBounds},
          {"debug_nan", r.debugNan},
          {"aovs", aovNames(r.aovs)}};
}

json materialJson(const MaterialDesc& m) {
  return {{"name", m.name},
          {"type", enumName(m.type)},
          {"albedo", v3(m.albedo)},
          {"roughness", m.roughness},
          {"emission", v3(m.emission)},
          {"ior", m.ior},
          {"texture", enumName(m.texture)},
          {"texture_scale", m.textureTileMetres}};
}

// Positions are written as placed: on_ground has already been applied.
json objectJson(const SdfObjectDesc& o, const std::vector<MaterialDesc>& materials) {
  return {{"type", enumName(o.type)},
          {"op", enumName(o.op)},
          {"blend", o.blendMetres},
          {"position", v3(o.position)},
          {"rotation", v3(o.rotationDeg)},
          {"scale", o.scale},
          {"size", v3(o.size)},
          {"radius", o.radiusMetres},
          {"height", o.heightMetres},
          {"top_radius", o.topRadiusMetres},
          {"tube", o.tubeMetres},
          {"rounding", o.roundingMetres},
          {"iterations", o.iterations},
          {"material", materials[size_t(o.material)].name},
          {"repeat_count", {o.repeatCount.x, o.repeatCount.y, o.repeatCount.z}},
          {"repeat_spacing", v3(o.repeatSpacingMetres)}};
}

// Positions are written as placed: on_ground has already been applied.
json lightJson(const LightDesc& l) {
  return {{"type", enumName(l.type)},      {"position", v3(l.position)},
          {"colour", v3(l.colour)},        {"intensity", l.intensity},
          {"range", l.rangeMetres},        {"radius", l.radiusMetres},
          {"direction", v3(l.direction)},  {"angle", l.outerAngleDeg},
          {"inner_angle", l.innerAngleDeg}};
}

}  // namespace

std::string sceneToJson(const Scene& s) {
  json j;
  j["name"] = s.name;
  j["camera"] = cameraJson(s.camera);
  j["terrain"] = terrainJson(s.terrain);
  j["sun"] = sunJson(s.sun);
  j["sky"] = skyJson(s.sky);
  j["fog"] = {{"density", s.fog.densityPerMetre},
              {"height_falloff", s.fog.heightFalloffMetres},
              {"colour", v3(s.fog.colour)}};
  j["atmosphere"] = {{"aerial_perspective", s.atmosphere.aerialPerspective},
                     {"density", s.atmosphere.density}};
  j["render"] = renderJson(s.render);
  if (!s.materials.empty()) {
    j["materials"] = json::array();
    for (const MaterialDesc& m : s.materials) j["materials"].push_back(materialJson(m));
  }
  if (!s.objects.empty()) {
    j["objects"] = json::array();
    for (const SdfObjectDesc& o : s.objects) j["objects"].push_back(objectJson(o, s.materials));
  }
  if (!s.lights.empty()) {
    j["lights"] = json::array();
    for (const LightDesc& l : s.lights) j["lights"].push_back(lightJson(l));
  }
  return j.dump(2) + "\n";
}

}  // namespace terra
