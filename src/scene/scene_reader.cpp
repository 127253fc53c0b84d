// The scene file's reader: one function per section, each reading and checking its
// keys through JsonReader (typed values, ranges, key-path errors). The set of keys that
// the readers ask for is the set of valid keys; finish() reports any other.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/error.h"
#include "core/input_file.h"
#include "scene/enums.h"
#include "scene/json_reader.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace terra {

namespace {

// Applies one "a.b[2].c=value" to the document, creating objects on the way; an index
// must name an element that the array already has (objects[0] of a scene with objects).
void applyOverride(json& doc, const SceneOverride& o, std::map<std::string, std::string>& origins) {
  const std::string& assignment = o.assignment;
  size_t eq = assignment.find('=');
  const std::string where =
      o.origin.empty() ? "--set " + assignment : o.origin + " " + assignment.substr(eq + 1);
  if (eq == std::string::npos || eq == 0) throw InputError(where, "expected key.path=value");
  std::string path = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::out_of_range&) {
    throw InputError(where, "number out of range");  // 1e309
  } catch (const json::parse_error&) {
    value = text;  // bare words are strings: --set terrain.heightmap=foo.png
  }
  json* node = &doc;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw InputError(where, "empty key in '" + path + "'");
    if (!node->is_object())
      throw InputError(where, "'" + path.substr(0, start - 1) + "' is not an object");
    // key[i]: element i of the array at key.
    std::optional<size_t> index;
    if (size_t open = key.find('['); open != std::string::npos) {
      const std::string digits = key.substr(open + 1, key.size() - open - 2);
      if (key.back() != ']' || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6)
        throw InputError(where, "expected key[index] in '" + key + "'");
      index = size_t(std::stoul(digits));
      key = key.substr(0, open);
      json& array = (*node)[key];
      if (!array.is_array() || *index >= array.size())
        throw InputError(where, "'" + key + "' has no element " + std::to_string(*index));
    }
    json& slot = index ? (*node)[key][*index] : (*node)[key];
    if (dot == std::string::npos) {
      slot = value;
      break;
    }
    node = &slot;
    if (node->is_null()) *node = json::object();
    start = dot + 1;
  }
  origins[path] = o.origin.empty() ? "--set " + path : o.origin;
}

std::string resolvePath(const JsonReader& r, const std::string& key, const std::string& value,
                        const std::string& baseDir) {
  if (value.empty()) return value;
  fs::path p(value);
  if (p.is_absolute()) return p.lexically_normal().string();
  // A path typed on the command line is relative to where the user is; one in a
  // scene file is relative to the scene file.
  if (r.fromCommandLine(key)) return p.lexically_normal().string();
  return (fs::path(baseDir) / p).lexically_normal().string();
}

glm::dvec3 normalised(JsonReader& r, const std::string& key, glm::dvec3 v) {
  double len = glm::length(v);
  if (!(len > 1e-12)) r.fail(key, "direction must not be zero");
  return v / len;
}

// The documented ranges of the scene's colours and extents: whatever the reader accepts
// renders without overflow (a radiance of 1e308 made NaN pixels).
constexpr double kMaxRadiance = 1e6;      // sky, fog, sun colour, emission, light colour
constexpr double kMaxExtentMetres = 1e7;  // terrain.size, per axis
constexpr double kMaxHeightMetres = 1e6;  // |terrain.height_range| values

// Everything a section reader needs beside the reader itself.
struct ReadContext {
  JsonReader& r;
  const std::string& baseDir;
  std::string path(const std::string& key) {
    return resolvePath(r, key, r.string(key, ""), baseDir);
  }
};

void readCamera(JsonReader& r, CameraDesc& c) {
  r.section("camera");
  c.position = r.vec3("camera.position", c.position);
  c.yawDeg = r.number("camera.yaw", c.yawDeg, -3600.0, 3600.0);
  c.pitchDeg = r.number("camera.pitch", c.pitchDeg, -90.0, 90.0);
  c.hasLookAt = r.has("camera.look_at");
  c.lookAt = r.vec3("camera.look_at", c.lookAt);
  if (c.hasLookAt && glm::length(c.lookAt - c.position) < 1e-9)
    r.fail("camera.look_at", "must differ from camera.position");
  c.fovYDeg = r.number("camera.fov", c.fovYDeg, 1.0, 170.0);
  c.timeSeconds = r.number("camera.time", c.timeSeconds, -1e9, 1e9);
  const size_t keys = r.objectArray("camera.path");
  c.path.clear();
  for (size_t i = 0; i < keys; ++i) {
    const std::string k = "camera.path[" + std::to_string(i) + "]";
    CameraKey key;
    if (!r.has(k + ".time") || !r.has(k + ".position") || !r.has(k + ".look_at"))
      r.fail(k, "every key needs time (seconds), position and look_at");
    key.timeSeconds = r.number(k + ".time", 0.0, -1e9, 1e9);
    key.position = r.vec3(k + ".position", {});
    key.lookAt = r.vec3(k + ".look_at", {});
    if (i > 0 && !(key.timeSeconds > c.path.back().timeSeconds))
      r.fail(k + ".time", "keys must be in increasing time");
    c.path.push_back(key);
  }
  if (!c.path.empty()) {
    const CameraKey at = evaluateCameraPath(c.path, c.timeSeconds);
    if (glm::length(at.lookAt - at.position) < 1e-9)
      r.fail("camera.path", "at camera.time " + formatNumber(c.timeSeconds) +
                                " the camera looks at its own position");
    c.position = at.position;
    c.lookAt = at.lookAt;
    c.hasLookAt = true;
  }
}

void readTerrain(ReadContext& ctx, TerrainDesc& t) {
  JsonReader& r = ctx.r;
  r.section("terrain");
  t.heightmap = ctx.path("terrain.heightmap");
  t.sizeGiven = r.has("terrain.size");
  t.heightRangeGiven = r.has("terrain.height_range");
  t.sizeMetres = r.vec2("terrain.size", t.sizeMetres, 0.0, kMaxExtentMetres);
  if (!(t.sizeMetres.x > 0.0 && t.sizeMetres.y > 0.0))
    r.fail("terrain.size", "both extents must be positive");
  t.centreMetres = r.vec2("terrain.centre", t.centreMetres);
  const glm::dvec2 rawSize = r.vec2("terrain.raw_size", glm::dvec2(t.raw.size), 0.0, 1 << 20);
  if (rawSize != glm::floor(rawSize) ||
      (rawSize != glm::dvec2(0.0) && (rawSize.x < 2 || rawSize.y < 2)))
    r.fail("terrain.raw_size", "expected two whole numbers of samples, each at least 2");
  t.raw.size = glm::ivec2(rawSize);
  t.raw.byteOrder = readEnum(r, "terrain.raw_byte_order", t.raw.byteOrder);
  t.heightRangeMetres =
      r.vec2("terrain.height_range", t.heightRangeMetres, -kMaxHeightMetres, kMaxHeightMetres);
  if (r.has("terrain.albedo"))
    t.albedo = r.vec3("terrain.albedo", {}, 0.0, 1.0);
  else
    r.vec3("terrain.albedo", {}, 0.0, 1.0);
  t.textureScaleMetres = r.number("terrain.texture_scale", t.textureScaleMetres, 1e-3, 1e6);
  t.edge = readEnum(r, "terrain.edge", t.edge);
  t.scatterDistanceMetres =
      r.number("terrain.scatter_distance", t.scatterDistanceMetres, 0.0, kMaxExtentMetres);
  const size_t layers = r.objectArray("terrain.scatter", kMaxScatterLayers, "layers");
  for (size_t i = 0; i < layers; ++i) {
    const std::string k = "terrain.scatter[" + std::to_string(i) + "]";
    ScatterLayerDesc l;
    l.kind = readEnum(r, k + ".kind", l.kind);
    l.spacingMetres = r.number(k + ".spacing", l.spacingMetres, 0.5, 1e4);
    l.density = r.number(k + ".density", l.density, 0.0, 1.0);
    l.heightMetres = r.number(k + ".height", l.heightMetres, 0.1, 500.0);
    l.crownWidthMetres = r.number(k + ".crown_width", l.crownWidthMetres, 0.0, 1000.0);
    l.variation = r.number(k + ".variation", l.variation, 0.0, 0.9);
    l.colour = r.vec3(k + ".colour", l.colour, 0.0, 1.0);
    l.seed = r.integer(k + ".seed", l.seed, 0, 1 << 30);
    l.maxSlope = r.number(k + ".max_slope", l.maxSlope, 0.0, 100.0);
    l.altitudeMetres = r.vec2(k + ".altitude", l.altitudeMetres, -1e6, 1e6);
    if (l.altitudeMetres.y < l.altitudeMetres.x)
      r.fail(k + ".altitude", "expected [low, high] with low <= high");
    if (l.crownWidth() * (1.0 + l.variation) > l.spacingMetres)
      r.fail(k + ".crown_width", "a crown of " +
                                     std::to_string(l.crownWidth() * (1.0 + l.variation)) +
                                     " m at its largest does not fit its " +
                                     std::to_string(l.spacingMetres) + " m cell (spacing)");
    t.scatter.push_back(l);
  }
  r.section("terrain.materials");
  t.materials.snowLine = r.number("terrain.materials.snow_line", t.materials.snowLine, 0.0, 2.0);
  t.materials.strata = r.number("terrain.materials.strata", t.materials.strata, 0.0, 1.0);
  t.materials.detail = r.number("terrain.materials.detail", t.materials.detail, 0.0, 1.0);
  t.materials.wetness = r.number("terrain.materials.wetness", t.materials.wetness, 0.0, 1.0);
  t.materials.scree = r.number("terrain.materials.scree", t.materials.scree, 0.0, 1.0);
  t.materials.colourVariation =
      r.number("terrain.materials.colour_variation", t.materials.colourVariation, 0.0, 1.0);
  static const char* kMaterialKeys[3] = {"terrain.rock_texture", "terrain.grass_texture",
                                         "terrain.snow_texture"};
  static const char* kMaterialFiles[3] = {"rock.png", "grass.png", "snow.png"};
  for (int i = 0; i < 3; ++i) {
    const std::string given = ctx.path(kMaterialKeys[i]);
    t.materialTextures[size_t(i)] =
        given.empty() ? (fs::path(materialTextureDir()) / kMaterialFiles[i]).string() : given;
  }
  if (t.heightRangeMetres.y < t.heightRangeMetres.x)
    r.fail("terrain.height_range", "expected [min, max] with min <= max");
  t.colourMap = ctx.path("terrain.colour_map");
  t.colourMapWeight = r.number("terrain.colour_map_weight", t.colourMapWeight, 0.0, 1.0);
  if (r.has("terrain.water_level"))
    t.waterLevelMetres = r.number("terrain.water_level", 0.0, -kMaxHeightMetres, kMaxHeightMetres);
  else
    r.number("terrain.water_level", 0.0, -kMaxHeightMetres, kMaxHeightMetres);
  t.waterAbsorptionPerMetre =
      r.vec3("terrain.water_absorption", t.waterAbsorptionPerMetre, 0.0, 1e3);
  t.waterColour = r.vec3("terrain.water_colour", t.waterColour, 0.0, 1.0);
  t.waveStrength = r.number("terrain.water_waves", t.waveStrength, 0.0, 4.0);
}

void readSun(JsonReader& r, SunDesc& sun) {
  r.section("sun");
  if (auto word = r.stringIfString("sun.direction")) {
    if (*word != "auto")
      r.fail("sun.direction", "expected [x, y, z] or \"auto\", got '" + *word + "'");
    sun.autoDirection = true;
  } else {
    sun.direction = normalised(r, "sun.direction", r.vec3("sun.direction", sun.direction));
  }
  if (auto word = r.stringIfString("sun.colour")) {
    if (*word != "auto")
      r.fail("sun.colour", "expected [r, g, b] or \"auto\", got '" + *word + "'");
    sun.autoColour = true;
  } else {
    sun.colour = r.vec3("sun.colour", sun.colour, 0.0, kMaxRadiance);
  }
  if (auto word = r.stringIfString("sun.intensity")) {
    if (*word != "auto")
      r.fail("sun.intensity", "expected a number or \"auto\", got '" + *word + "'");
    sun.autoIntensity = true;
  } else {
    sun.intensity = r.number("sun.intensity", sun.intensity, 0.0, 1e6);
  }
  sun.shadows = r.boolean("sun.shadows", sun.shadows);
  sun.shadowMethod = readEnum(r, "sun.shadow_method", sun.shadowMethod);
  sun.throughAtmosphere = r.boolean("sun.through_atmosphere", sun.throughAtmosphere);
  sun.shadowAngularRadiusDeg =
      r.number("sun.shadow_softness", sun.shadowAngularRadiusDeg, 0.0, 45.0);
}

void readSky(ReadContext& ctx, SkyDesc& sky) {
  JsonReader& r = ctx.r;
  r.section("sky");
  sky.cubemap = ctx.path("sky.cubemap");
  std::vector<std::string> faces = r.strings("sky.faces", 6);
  for (size_t i = 0; i < faces.size(); ++i)
    sky.faces[i] = resolvePath(r, "sky.faces", faces[i], ctx.baseDir);
  if (!sky.cubemap.empty() && !faces.empty())
    r.fail("sky.faces", "give sky.cubemap or sky.faces, not both");
  const bool hasCube = !sky.cubemap.empty() || !faces.empty();
  sky.type = readEnum(r, "sky.type", hasCube ? SkyType::Cubemap : SkyType::Procedural);
  if (hasCube && sky.type != SkyType::Cubemap) {
    // A cubemap swapped in from the command line replaces the file's sky type; in the
    // file itself the two keys contradict each other.
    const bool cubeFromCli = r.fromCommandLine("sky.cubemap") || r.fromCommandLine("sky.faces");
    if (!cubeFromCli || r.fromCommandLine("sky.type"))
      r.fail("sky.type",
             std::string("'") + enumName(sky.type) + "' contradicts sky.cubemap/sky.faces");
    sky.type = SkyType::Cubemap;
  }
  if (sky.type == SkyType::Cubemap && !hasCube)
    r.fail("sky.type", "'cubemap' needs sky.cubemap or sky.faces");
  sky.rotationDeg = r.number("sky.rotation", sky.rotationDeg, -3600.0, 3600.0);
  sky.maxFaceSize = r.integer("sky.max_face_size", sky.maxFaceSize, 4, kMaxSkyFaceSize);
  sky.resolution = r.integer("sky.resolution", sky.resolution, 4, 2048);
  sky.turbidity = r.number("sky.turbidity", sky.turbidity, 0.0, 64.0);
  if (r.has("sky.sun_disc"))
    sky.sunDisc = r.boolean("sky.sun_disc", true);
  else
    r.boolean("sky.sun_disc", true);
  sky.zenith = r.vec3("sky.zenith", sky.zenith, 0.0, kMaxRadiance);
  sky.horizon = r.vec3("sky.horizon", sky.horizon, 0.0, kMaxRadiance);
  sky.ground = r.vec3("sky.ground", sky.ground, 0.0, kMaxRadiance);
  sky.intensity = r.number("sky.intensity", sky.intensity, 0.0, 1e6);

  r.section("sky.clouds");
  CloudsDesc& c = sky.clouds;
  c.coverage = r.number("sky.clouds.coverage", c.coverage, 0.0, 1.0);
  c.altitudeMetres = r.number("sky.clouds.altitude", c.altitudeMetres, 0.0, 20000.0);
  c.thicknessMetres = r.number("sky.clouds.thickness", c.thicknessMetres, 10.0, 10000.0);
  c.scaleMetres = r.number("sky.clouds.scale", c.scaleMetres, 10.0, 1e6);
  c.density = r.number("sky.clouds.density", c.density, 0.0, 100.0);
  c.windOffsetMetres = r.vec2("sky.clouds.wind_offset", c.windOffsetMetres, -1e9, 1e9);
  c.shadows = r.boolean("sky.clouds.shadows", c.shadows);
  if (c.any() && sky.type != SkyType::Procedural)
    r.fail("sky.clouds.coverage",
           std::string("clouds need the procedural sky, not '") + enumName(sky.type) + "'");
}

void readFog(JsonReader& r, FogDesc& fog) {
  r.section("fog");
  fog.densityPerMetre = r.number("fog.density", fog.densityPerMetre, 0.0, 1.0);
  fog.heightFalloffMetres = r.number("fog.height_falloff", fog.heightFalloffMetres, 1e-3, 1e7);
  fog.colour = r.vec3("fog.colour", fog.colour, 0.0, kMaxRadiance);
}

void readAtmosphere(JsonReader& r, AtmosphereDesc& a) {
  r.section("atmosphere");
  a.aerialPerspective = r.boolean("atmosphere.aerial_perspective", a.aerialPerspective);
  a.density = r.number("atmosphere.density", a.density, 0.0, 100.0);
}

void readRender(JsonReader& r, RenderDesc& rd) {
  r.section("render");
  rd.width = r.integer("render.width", rd.width, 1, 16384);
  rd.height = r.integer("render.height", rd.height, 1, 16384);
  rd.spp = r.integer("render.spp", rd.spp, 1, 4096);
  rd.firstSample = r.integer("render.first_sample", rd.firstSample, 0, 1 << 20);
  rd.noiseThreshold = r.number("render.noise_threshold", rd.noiseThreshold, 0.0, 1.0);
  rd.aaContrast = r.number("render.aa_contrast", rd.aaContrast, 0.0, 1.0);
  rd.method = readEnum(r, "render.method", rd.method);
  rd.steps = r.integer("render.steps", rd.steps, 0, 1 << 20);
  rd.binarySteps = r.integer("render.binary_steps", rd.binarySteps, 1, 32);
  rd.exposure = r.number("render.exposure", rd.exposure, -32.0, 32.0);
  rd.toneMap = readEnum(r, "render.tonemap", rd.toneMap);
  rd.autoExposure = r.boolean("render.auto_exposure", rd.autoExposure);
  rd.tileSize = r.integer("render.tile", rd.tileSize, 16, 4096);
  rd.anisotropy = r.integer("render.anisotropy", rd.anisotropy, 1, 16);
  rd.maxDepth = r.integer("render.max_depth", rd.maxDepth, 0, 16);
  rd.ao = r.boolean("render.ao", rd.ao);
  rd.objectBounds = r.boolean("render.object_bounds", rd.objectBounds);
  rd.debugNan = r.boolean("render.debug_nan", rd.debugNan);
  for (const std::string& name : r.strings("render.aovs", JsonReader::kAnyLength)) {
    const std::optional<Aov> aov = enumFromName<Aov>(name);
    if (!aov)
      r.fail("render.aovs", "unknown AOV '" + shortenForMessage(name, 40) +
                                "', expected some of: z, n, p, steps, id, albedo");
    rd.aovs |= aovBit(*aov);
  }
}

void readMaterials(JsonReader& r, std::vector<MaterialDesc>& materials) {
  const size_t n = r.objectArray("materials", kMaxMaterials, "materials");
  for (size_t i = 0; i < n; ++i) {
    const std::string k = "materials[" + std::to_string(i) + "]";
    MaterialDesc m;
    m.name = r.string(k + ".name", "");
    if (m.name.empty()) r.fail(k + ".name", "every material needs a name");
    for (const auto& other : materials)
      if (other.name == m.name) r.fail(k + ".name", "material '" + m.name + "' is defined twice");
    m.type = readEnum(r, k + ".type", m.type);
    m.albedo = r.vec3(k + ".albedo", m.albedo, 0.0, 1.0);
    m.roughness = r.number(k + ".roughness", m.roughness, 0.0, 1.0);
    m.emission = r.vec3(k + ".emission", m.emission, 0.0, kMaxRadiance);
    m.ior = r.number(k + ".ior", m.ior, 1.0, 4.0);
    m.texture = readEnum(r, k + ".texture", m.texture);
    m.textureTileMetres = r.number(k + ".texture_scale", m.textureTileMetres, 1e-3, 1e6);
    materials.push_back(m);
  }
}

// Objects after the materials: each names one. Checks that need the shapes' extents
// (repetition that would overlap) are the SDF module's, in validateObjects.
void readObjects(JsonReader& r, std::vector<SdfObjectDesc>& objects,
                 std::vector<MaterialDesc>& materials) {
  const size_t n = r.objectArray("objects", kMaxSdfObjects, "objects");
  if (n > 0 && materials.empty()) materials.push_back(MaterialDesc{"default"});
  for (size_t i = 0; i < n; ++i) {
    const std::string k = "objects[" + std::to_string(i) + "]";
    SdfObjectDesc o;
    o.type = readEnum(r, k + ".type", o.type);
    o.op = readEnum(r, k + ".op", o.op);
    o.blendMetres = r.number(k + ".blend", o.blendMetres, 0.0, 1e6);
    o.position = r.vec3(k + ".position", o.position);
    o.rotationDeg = r.vec3(k + ".rotation", o.rotationDeg);
    o.scale = r.number(k + ".scale", o.scale, 1e-6, 1e6);
    o.size = r.vec3(k + ".size", o.size);
    if (!(o.size.x > 0 && o.size.y > 0 && o.size.z > 0))
      r.fail(k + ".size", "extents must be positive");
    o.radiusMetres = r.number(k + ".radius", o.radiusMetres, 0.0, 1e7);
    o.heightMetres = r.number(k + ".height", o.heightMetres, 0.0, 1e7);
    o.topRadiusMetres = r.number(k + ".top_radius", o.topRadiusMetres, 0.0, 1e7);
    o.tubeMetres = r.number(k + ".tube", o.tubeMetres, 0.0, 1e7);
    o.roundingMetres = r.number(k + ".rounding", o.roundingMetres, 0.0, 1e7);
    o.iterations = r.integer(k + ".iterations", o.iterations, 0, 64);
    o.onGround = r.boolean(k + ".on_ground", o.onGround);
    const glm::dvec3 count = r.vec3(k + ".repeat_count", glm::dvec3(1.0));
    for (int a = 0; a < 3; ++a)
      if (!(count[a] >= 1.0 && count[a] <= 1024.0 && count[a] == std::floor(count[a])))
        r.fail(k + ".repeat_count",
               "expected whole numbers 1 … 1024, got " + formatNumber(count[a]));
    o.repeatCount = glm::ivec3(count);
    o.repeatSpacingMetres = r.vec3(k + ".repeat_spacing", o.repeatSpacingMetres);
    if (!(glm::all(glm::greaterThanEqual(o.repeatSpacingMetres, glm::dvec3(0.0)))))
      r.fail(k + ".repeat_spacing", "spacings must not be negative");
    const std::string mat = r.string(k + ".material", materials.front().name);
    auto it = std::find_if(materials.begin(), materials.end(),
                           [&](const MaterialDesc& m) { return m.name == mat; });
    if (it == materials.end()) r.fail(k + ".material", "no material named '" + mat + "'");
    o.material = int(it - materials.begin());
    objects.push_back(o);
  }
}

void readLights(JsonReader& r, std::vector<LightDesc>& lights) {
  const size_t n = r.objectArray("lights", kMaxLights, "lights");
  for (size_t i = 0; i < n; ++i) {
    const std::string k = "lights[" + std::to_string(i) + "]";
    LightDesc l;
    l.type = readEnum(r, k + ".type", l.type);
    l.position = r.vec3(k + ".position", l.position);
    l.colour = r.vec3(k + ".colour", l.colour, 0.0, kMaxRadiance);
    l.intensity = r.number(k + ".intensity", l.intensity, 0.0, 1e9);
    l.rangeMetres = r.number(k + ".range", l.rangeMetres, 0.0, 1e6);
    l.radiusMetres = r.number(k + ".radius", l.radiusMetres, 0.0, 1e4);
    l.onGround = r.boolean(k + ".on_ground", l.onGround);
    l.direction = normalised(r, k + ".direction", r.vec3(k + ".direction", l.direction));
    l.outerAngleDeg = r.number(k + ".angle", l.outerAngleDeg, 0.1, 89.9);
    l.innerAngleDeg = r.number(k + ".inner_angle", std::min(l.innerAngleDeg, l.outerAngleDeg), 0.0,
                               l.outerAngleDeg);
    lights.push_back(l);
  }
}

}  // namespace

nlohmann::json parseJsonObject(const std::string& text, const std::string& fileLabel) {
  json doc;
  try {
    doc = json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    // nlohmann's messages start with "[json.exception.parse_error.101] parse error at line
    // 3, column 5: ..." or "[json.exception.out_of_range.406] number overflow parsing
    // '1e309'": the part after the bracket is the user's.
    std::string msg = e.what();
    const size_t pos = msg.find("] ");
    throw InputError(fileLabel,
                     "malformed JSON: " + (pos == std::string::npos ? msg : msg.substr(pos + 2)));
  }
  if (!doc.is_object())
    throw InputError(fileLabel, "expected a JSON object at top level, got " + jsonTypeName(doc));
  return doc;
}

Scene parseScene(const std::string& text, const std::string& fileLabel, const std::string& baseDir,
                 const SceneOverrides& sets, std::set<std::string>* knownKeys) {
  json doc = parseJsonObject(text, fileLabel);
  std::map<std::string, std::string> origins;
  for (const auto& s : sets) applyOverride(doc, s, origins);

  JsonReader r(doc, fileLabel, origins);
  ReadContext ctx{r, baseDir};
  Scene s;
  s.file = fileLabel;
  s.keyOrigins = origins;
  s.name = r.string("name", fs::path(fileLabel).stem().string());
  readCamera(r, s.camera);
  readTerrain(ctx, s.terrain);
  readSun(r, s.sun);
  readSky(ctx, s.sky);
  readFog(r, s.fog);
  readAtmosphere(r, s.atmosphere);
  readRender(r, s.render);
  readMaterials(r, s.materials);
  readObjects(r, s.objects, s.materials);
  readLights(r, s.lights);
  r.finish();
  if (knownKeys) *knownKeys = r.knownKeys();
  return s;
}

}  // namespace terra
