#include "scene/scene.h"

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "scene/json_reader.h"
#include "sdf/sdf_scene.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace terra {

const char* methodName(MarchMethod m) {
  switch (m) {
    case MarchMethod::Cone:
      return "cone";
    case MarchMethod::Pom:
      return "pom";
    case MarchMethod::Linear:
      return "linear";
  }
  return "?";
}

int defaultSteps(MarchMethod m) {
  switch (m) {
    case MarchMethod::Cone:
      return 512;
    case MarchMethod::Pom:
      return 256;
    case MarchMethod::Linear:
      return 1024;
  }
  return 256;
}

std::string materialTextureDir() {
  if (const char* d = std::getenv("TERRAMARCH_TEXTURE_DIR"); d && *d)
    return (fs::path(d) / "materials").string();
  return TERRAMARCH_TEXTURE_DIR "/materials";
}

namespace {

// Applies one "a.b.c=value" to the document, creating objects on the way.
void applyOverride(json& doc, const std::string& assignment,
                   std::map<std::string, std::string>& origins) {
  const std::string where = "--set " + assignment;
  size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment, "expected key.path=value");
  std::string path = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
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
    if (dot == std::string::npos) {
      (*node)[key] = value;
      break;
    }
    node = &(*node)[key];
    if (node->is_null()) *node = json::object();
    start = dot + 1;
  }
  origins[path] = "--set";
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

}  // namespace

Scene parseScene(const std::string& text, const std::string& fileLabel, const std::string& baseDir,
                 const std::vector<std::string>& sets, std::set<std::string>* knownKeys) {
  json doc;
  try {
    doc = json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at line 3,
    // column 5: ..."
    size_t pos = msg.find("parse error");
    throw InputError(fileLabel,
                     "malformed JSON: " + (pos == std::string::npos ? msg : msg.substr(pos)));
  }
  if (!doc.is_object())
    throw InputError(fileLabel, "expected a JSON object at top level, got " + jsonTypeName(doc));
  std::map<std::string, std::string> origins;
  for (const auto& s : sets) applyOverride(doc, s, origins);
  for (auto& [path, origin] : origins) origin = "--set " + path;

  JsonReader r(doc, fileLabel, origins);
  Scene s;
  s.file = fileLabel;
  s.name = r.string("name", fs::path(fileLabel).stem().string());

  r.section("camera");
  CameraDesc& c = s.camera;
  c.position = r.vec3("camera.position", c.position);
  c.yawDeg = r.number("camera.yaw", c.yawDeg, -3600.0, 3600.0);
  c.pitchDeg = r.number("camera.pitch", c.pitchDeg, -90.0, 90.0);
  c.hasLookAt = r.has("camera.look_at");
  c.lookAt = r.vec3("camera.look_at", c.lookAt);
  if (c.hasLookAt && glm::length(c.lookAt - c.position) < 1e-9)
    r.fail("camera.look_at", "must differ from camera.position");
  c.fovYDeg = r.number("camera.fov", c.fovYDeg, 1.0, 170.0);

  r.section("terrain");
  TerrainDesc& t = s.terrain;
  t.heightmap = resolvePath(r, "terrain.heightmap", r.string("terrain.heightmap", ""), baseDir);
  t.sizeMetres = r.vec2("terrain.size", t.sizeMetres);
  if (!(t.sizeMetres.x > 0.0 && t.sizeMetres.y > 0.0))
    r.fail("terrain.size", "both extents must be positive");
  t.centreMetres = r.vec2("terrain.centre", t.centreMetres);
  t.heightRangeMetres = r.vec2("terrain.height_range", t.heightRangeMetres);
  if (r.has("terrain.albedo"))
    t.albedo = r.vec3("terrain.albedo", {});
  else
    r.vec3("terrain.albedo", {});
  t.textureScaleMetres = r.number("terrain.texture_scale", t.textureScaleMetres, 1e-3, 1e6);
  static const char* kMaterialKeys[3] = {"terrain.rock_texture", "terrain.grass_texture",
                                         "terrain.snow_texture"};
  static const char* kMaterialFiles[3] = {"rock.png", "grass.png", "snow.png"};
  for (int i = 0; i < 3; ++i) {
    const std::string given = r.string(kMaterialKeys[i], "");
    t.materialTextures[size_t(i)] =
        given.empty() ? (fs::path(materialTextureDir()) / kMaterialFiles[i]).string()
                      : resolvePath(r, kMaterialKeys[i], given, baseDir);
  }
  if (t.heightRangeMetres.y < t.heightRangeMetres.x)
    r.fail("terrain.height_range", "expected [min, max] with min <= max");

  r.section("sun");
  if (auto word = r.stringIfString("sun.direction")) {
    if (*word != "auto")
      r.fail("sun.direction", "expected [x, y, z] or \"auto\", got '" + *word + "'");
    s.sun.autoDirection = true;
  } else {
    s.sun.direction = normalised(r, "sun.direction", r.vec3("sun.direction", s.sun.direction));
  }
  s.sun.colour = r.vec3("sun.colour", s.sun.colour);
  s.sun.intensity = r.number("sun.intensity", s.sun.intensity, 0.0, 1e6);
  s.sun.shadows = r.boolean("sun.shadows", s.sun.shadows);
  s.sun.shadowAngularRadiusDeg =
      r.number("sun.shadow_softness", s.sun.shadowAngularRadiusDeg, 0.0, 45.0);

  r.section("sky");
  SkyDesc& sky = s.sky;
  sky.cubemap = resolvePath(r, "sky.cubemap", r.string("sky.cubemap", ""), baseDir);
  std::vector<std::string> faces = r.strings("sky.faces", 6);
  for (size_t i = 0; i < faces.size(); ++i)
    sky.faces[i] = resolvePath(r, "sky.faces", faces[i], baseDir);
  if (!sky.cubemap.empty() && !faces.empty())
    r.fail("sky.faces", "give sky.cubemap or sky.faces, not both");
  const bool hasCube = !sky.cubemap.empty() || !faces.empty();
  std::string skyType = r.choice("sky.type", hasCube ? "cubemap" : "procedural",
                                 {"procedural", "gradient", "cubemap"});
  if (hasCube && skyType != "cubemap") {
    // A cubemap swapped in from the command line replaces the file's sky type; in the
    // file itself the two keys contradict each other.
    const bool cubeFromCli = r.fromCommandLine("sky.cubemap") || r.fromCommandLine("sky.faces");
    if (!cubeFromCli || r.fromCommandLine("sky.type"))
      r.fail("sky.type", "'" + skyType + "' contradicts sky.cubemap/sky.faces");
    skyType = "cubemap";
  }
  sky.type = skyType == "cubemap"    ? SkyType::Cubemap
             : skyType == "gradient" ? SkyType::Gradient
                                     : SkyType::Procedural;
  if (sky.type == SkyType::Cubemap && !hasCube)
    r.fail("sky.type", "'cubemap' needs sky.cubemap or sky.faces");
  sky.rotationDeg = r.number("sky.rotation", sky.rotationDeg, -3600.0, 3600.0);
  sky.maxFaceSize = r.integer("sky.max_face_size", sky.maxFaceSize, 4, 8192);
  sky.resolution = r.integer("sky.resolution", sky.resolution, 4, 2048);
  sky.turbidity = r.number("sky.turbidity", sky.turbidity, 0.0, 64.0);
  if (r.has("sky.sun_disc"))
    sky.sunDisc = r.boolean("sky.sun_disc", true);
  else
    r.boolean("sky.sun_disc", true);
  s.sky.zenith = r.vec3("sky.zenith", s.sky.zenith);
  s.sky.horizon = r.vec3("sky.horizon", s.sky.horizon);
  s.sky.ground = r.vec3("sky.ground", s.sky.ground);
  s.sky.intensity = r.number("sky.intensity", s.sky.intensity, 0.0, 1e6);

  r.section("fog");
  s.fog.densityPerMetre = r.number("fog.density", s.fog.densityPerMetre, 0.0, 1.0);
  s.fog.heightFalloffMetres = r.number("fog.height_falloff", s.fog.heightFalloffMetres, 1e-3, 1e7);
  s.fog.colour = r.vec3("fog.colour", s.fog.colour);

  r.section("render");
  RenderDesc& rd = s.render;
  rd.width = r.integer("render.width", rd.width, 1, 16384);
  rd.height = r.integer("render.height", rd.height, 1, 16384);
  rd.spp = r.integer("render.spp", rd.spp, 1, 4096);
  const std::string method =
      r.choice("render.method", methodName(rd.method), {"cone", "pom", "linear"});
  rd.method = method == "cone"  ? MarchMethod::Cone
              : method == "pom" ? MarchMethod::Pom
                                : MarchMethod::Linear;
  rd.steps = r.integer("render.steps", rd.steps, 0, 1 << 20);
  rd.exposure = r.number("render.exposure", rd.exposure, -32.0, 32.0);
  rd.toneMap = r.choice("render.tonemap", rd.toneMap, {"aces", "linear"});
  rd.tileSize = r.integer("render.tile", rd.tileSize, 16, 4096);
  rd.anisotropy = r.integer("render.anisotropy", rd.anisotropy, 1, 16);
  rd.maxDepth = r.integer("render.max_depth", rd.maxDepth, 0, 16);
  rd.ao = r.boolean("render.ao", rd.ao);

  const size_t nMaterials = r.objectArray("materials");
  for (size_t i = 0; i < nMaterials; ++i) {
    const std::string k = "materials[" + std::to_string(i) + "]";
    MaterialDesc m;
    m.name = r.string(k + ".name", "");
    if (m.name.empty()) r.fail(k + ".name", "every material needs a name");
    for (const auto& other : s.materials)
      if (other.name == m.name) r.fail(k + ".name", "material '" + m.name + "' is defined twice");
    const std::string type =
        r.choice(k + ".type", "diffuse", {"diffuse", "metal", "emissive", "mirror", "glass"});
    m.type = type == "metal"      ? MaterialType::Metal
             : type == "emissive" ? MaterialType::Emissive
             : type == "mirror"   ? MaterialType::Mirror
             : type == "glass"    ? MaterialType::Glass
                                  : MaterialType::Diffuse;
    m.albedo = r.vec3(k + ".albedo", m.albedo);
    m.roughness = r.number(k + ".roughness", m.roughness, 0.0, 1.0);
    m.emission = r.vec3(k + ".emission", m.emission);
    m.ior = r.number(k + ".ior", m.ior, 1.0, 4.0);
    const std::string texture = r.choice(k + ".texture", "none", {"none", "rock", "grass", "snow"});
    m.texture = texture == "rock" ? 1 : texture == "grass" ? 2 : texture == "snow" ? 3 : 0;
    m.textureTileMetres = r.number(k + ".texture_scale", m.textureTileMetres, 1e-3, 1e6);
    s.materials.push_back(m);
  }
  if (s.materials.size() > 16)
    r.fail("materials", "at most 16 materials, got " + std::to_string(s.materials.size()));
  const size_t nObjects = r.objectArray("objects");
  if (nObjects > kMaxSdfObjects)
    r.fail("objects", "at most " + std::to_string(kMaxSdfObjects) + " objects, got " +
                          std::to_string(nObjects));
  if (nObjects > 0 && s.materials.empty()) s.materials.push_back(MaterialDesc{"default"});
  static const std::vector<std::string> kTypes = {"sphere",  "box",        "round_box", "torus",
                                                  "capsule", "cylinder",   "cone",      "hex_prism",
                                                  "menger",  "mandelbulb", "mandelbox"};
  static const std::vector<std::string> kOps = {
      "union", "subtract", "intersect", "smooth_union", "smooth_subtract", "smooth_intersect"};
  for (size_t i = 0; i < nObjects; ++i) {
    const std::string k = "objects[" + std::to_string(i) + "]";
    SdfObjectDesc o;
    const std::string type = r.choice(k + ".type", "sphere", kTypes);
    o.type = SdfType(std::find(kTypes.begin(), kTypes.end(), type) - kTypes.begin());
    const std::string op = r.choice(k + ".op", "union", kOps);
    o.op = SdfOp(std::find(kOps.begin(), kOps.end(), op) - kOps.begin());
    o.blendMetres = r.number(k + ".blend", 0.0, 0.0, 1e6);
    o.position = r.vec3(k + ".position", o.position);
    o.rotationDeg = r.vec3(k + ".rotation", o.rotationDeg);
    o.scale = r.number(k + ".scale", 1.0, 1e-6, 1e6);
    o.size = r.vec3(k + ".size", o.size);
    if (!(o.size.x > 0 && o.size.y > 0 && o.size.z > 0))
      r.fail(k + ".size", "extents must be positive");
    o.a = r.number(k + ".radius", 1.0, 0.0, 1e7);
    o.b = r.number(k + ".height", 2.0, 0.0, 1e7);
    o.c = r.number(k + ".top_radius", 0.0, 0.0, 1e7);
    if (o.type == SdfType::Torus)
      o.b = r.number(k + ".tube", 0.25, 0.0, 1e7);
    else
      r.number(k + ".tube", 0.25, 0.0, 1e7);
    if (o.type == SdfType::RoundBox)
      o.a = r.number(k + ".rounding", 0.1, 0.0, 1e7);
    else
      r.number(k + ".rounding", 0.1, 0.0, 1e7);
    o.iterations = r.integer(k + ".iterations", 0, 0, 64);
    o.onGround = r.boolean(k + ".on_ground", false);
    const glm::dvec3 count = r.vec3(k + ".repeat_count", glm::dvec3(1.0));
    for (int a = 0; a < 3; ++a)
      if (!(count[a] >= 1.0 && count[a] <= 1024.0 && count[a] == std::floor(count[a])))
        r.fail(k + ".repeat_count",
               "expected whole numbers 1 … 1024, got " + formatNumber(count[a]));
    o.repeatCount = glm::ivec3(count);
    o.repeatSpacingMetres = r.vec3(k + ".repeat_spacing", o.repeatSpacingMetres);
    if (!(glm::all(glm::greaterThanEqual(o.repeatSpacingMetres, glm::dvec3(0.0)))))
      r.fail(k + ".repeat_spacing", "spacings must not be negative");
    if (o.repeated()) {
      // Each copy is evaluated with its nearest neighbours only, which is exact when no
      // copy reaches into a neighbour's cell.
      const glm::dvec3 extent = objectExtentMetres(o);
      static const char* kAxes = "xyz";
      for (int a = 0; a < 3; ++a)
        if (o.repeatCount[a] > 1 && o.repeatSpacingMetres[a] < 2.0 * extent[a])
          r.fail(k + ".repeat_spacing", std::string("copies would overlap: at least ") +
                                            formatNumber(2.0 * extent[a]) + " m needed along " +
                                            kAxes[a] + ", got " +
                                            formatNumber(o.repeatSpacingMetres[a]));
    }
    const std::string mat = r.string(k + ".material", s.materials.front().name);
    auto it = std::find_if(s.materials.begin(), s.materials.end(),
                           [&](const MaterialDesc& m) { return m.name == mat; });
    if (it == s.materials.end()) r.fail(k + ".material", "no material named '" + mat + "'");
    o.material = int(it - s.materials.begin());
    s.objects.push_back(o);
  }

  const size_t nLights = r.objectArray("lights");
  if (nLights > kMaxLights)
    r.fail("lights",
           "at most " + std::to_string(kMaxLights) + " lights, got " + std::to_string(nLights));
  for (size_t i = 0; i < nLights; ++i) {
    const std::string k = "lights[" + std::to_string(i) + "]";
    LightDesc l;
    l.type = r.choice(k + ".type", "point", {"point", "spot"}) == "spot" ? LightType::Spot
                                                                         : LightType::Point;
    l.position = r.vec3(k + ".position", l.position);
    l.colour = r.vec3(k + ".colour", l.colour);
    if (!(l.colour.x >= 0 && l.colour.y >= 0 && l.colour.z >= 0))
      r.fail(k + ".colour", "components must not be negative");
    l.intensity = r.number(k + ".intensity", l.intensity, 0.0, 1e9);
    l.rangeMetres = r.number(k + ".range", l.rangeMetres, 0.0, 1e6);
    l.radiusMetres = r.number(k + ".radius", l.radiusMetres, 0.0, 1e4);
    l.onGround = r.boolean(k + ".on_ground", l.onGround);
    l.direction = normalised(r, k + ".direction", r.vec3(k + ".direction", l.direction));
    l.outerAngleDeg = r.number(k + ".angle", l.outerAngleDeg, 0.1, 89.9);
    l.innerAngleDeg = r.number(k + ".inner_angle", std::min(l.innerAngleDeg, l.outerAngleDeg), 0.0,
                               l.outerAngleDeg);
    s.lights.push_back(l);
  }

  r.finish();
  if (knownKeys) *knownKeys = r.knownKeys();
  return s;
}

std::string sceneToJson(const Scene& s) {
  auto v3 = [](const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); };
  auto v2 = [](const glm::dvec2& v) { return json::array({v.x, v.y}); };
  auto absPath = [](const std::string& p) {
    return p.empty() ? p : fs::absolute(p).lexically_normal().string();
  };
  json j;
  j["name"] = s.name;
  j["camera"] = {{"position", v3(s.camera.position)}, {"fov", s.camera.fovYDeg}};
  if (s.camera.hasLookAt) {
    j["camera"]["look_at"] = v3(s.camera.lookAt);
  } else {
    j["camera"]["yaw"] = s.camera.yawDeg;
    j["camera"]["pitch"] = s.camera.pitchDeg;
  }
  json& t = j["terrain"];
  if (!s.terrain.heightmap.empty()) t["heightmap"] = absPath(s.terrain.heightmap);
  t["size"] = v2(s.terrain.sizeMetres);
  t["centre"] = v2(s.terrain.centreMetres);
  t["height_range"] = v2(s.terrain.heightRangeMetres);
  if (s.terrain.albedo) t["albedo"] = v3(*s.terrain.albedo);
  t["texture_scale"] = s.terrain.textureScaleMetres;
  t["rock_texture"] = absPath(s.terrain.materialTextures[0]);
  t["grass_texture"] = absPath(s.terrain.materialTextures[1]);
  t["snow_texture"] = absPath(s.terrain.materialTextures[2]);
  j["sun"] = {{"direction", v3(s.sun.direction)},
              {"colour", v3(s.sun.colour)},
              {"intensity", s.sun.intensity},
              {"shadows", s.sun.shadows},
              {"shadow_softness", s.sun.shadowAngularRadiusDeg}};
  json& k = j["sky"];
  const SkyDesc& sky = s.sky;
  k["type"] = sky.type == SkyType::Cubemap    ? "cubemap"
              : sky.type == SkyType::Gradient ? "gradient"
                                              : "procedural";
  if (!sky.cubemap.empty()) k["cubemap"] = absPath(sky.cubemap);
  if (!sky.faces[0].empty()) {
    k["faces"] = json::array();
    for (const auto& f : sky.faces) k["faces"].push_back(absPath(f));
  }
  k["rotation"] = sky.rotationDeg;
  k["max_face_size"] = sky.maxFaceSize;
  k["resolution"] = sky.resolution;
  k["turbidity"] = sky.turbidity;
  if (sky.sunDisc) k["sun_disc"] = *sky.sunDisc;
  k["zenith"] = v3(sky.zenith);
  k["horizon"] = v3(sky.horizon);
  k["ground"] = v3(sky.ground);
  k["intensity"] = sky.intensity;
  j["fog"] = {{"density", s.fog.densityPerMetre},
              {"height_falloff", s.fog.heightFalloffMetres},
              {"colour", v3(s.fog.colour)}};
  const RenderDesc& r = s.render;
  j["render"] = {{"width", r.width},
                 {"height", r.height},
                 {"spp", r.spp},
                 {"method", methodName(r.method)},
                 {"steps", r.steps},
                 {"exposure", r.exposure},
                 {"tonemap", r.toneMap},
                 {"tile", r.tileSize},
                 {"anisotropy", r.anisotropy},
                 {"max_depth", r.maxDepth},
                 {"ao", r.ao}};
  static const char* kMaterialTypes[] = {"diffuse", "metal", "emissive", "mirror", "glass"};
  static const char* kObjectTypes[] = {"sphere",  "box",        "round_box", "torus",
                                       "capsule", "cylinder",   "cone",      "hex_prism",
                                       "menger",  "mandelbulb", "mandelbox"};
  static const char* kOps[] = {"union",        "subtract",        "intersect",
                               "smooth_union", "smooth_subtract", "smooth_intersect"};
  static const char* kTextures[] = {"none", "rock", "grass", "snow"};
  if (!s.materials.empty()) {
    j["materials"] = json::array();
    for (const MaterialDesc& m : s.materials)
      j["materials"].push_back({{"name", m.name},
                                {"type", kMaterialTypes[int(m.type)]},
                                {"albedo", v3(m.albedo)},
                                {"roughness", m.roughness},
                                {"emission", v3(m.emission)},
                                {"ior", m.ior},
                                {"texture", kTextures[m.texture]},
                                {"texture_scale", m.textureTileMetres}});
  }
  if (!s.objects.empty()) {
    j["objects"] = json::array();
    for (const SdfObjectDesc& o : s.objects) {
      // Positions are written as placed: on_ground has already been applied.
      json e = {{"type", kObjectTypes[int(o.type)]},
                {"op", kOps[int(o.op)]},
                {"blend", o.blendMetres},
                {"position", v3(o.position)},
                {"rotation", v3(o.rotationDeg)},
                {"scale", o.scale},
                {"size", v3(o.size)},
                {"height", o.b},
                {"top_radius", o.c},
                {"iterations", o.iterations},
                {"material", s.materials[size_t(o.material)].name},
                {"repeat_count", {o.repeatCount.x, o.repeatCount.y, o.repeatCount.z}},
                {"repeat_spacing", v3(o.repeatSpacingMetres)}};
      if (o.type == SdfType::Torus)
        e["tube"] = o.b, e["radius"] = o.a;
      else if (o.type == SdfType::RoundBox)
        e["rounding"] = o.a;
      else
        e["radius"] = o.a;
      j["objects"].push_back(e);
    }
  }
  if (!s.lights.empty()) {
    j["lights"] = json::array();
    for (const LightDesc& l : s.lights)
      // Positions are written as placed: on_ground has already been applied.
      j["lights"].push_back({{"type", l.type == LightType::Spot ? "spot" : "point"},
                             {"position", v3(l.position)},
                             {"colour", v3(l.colour)},
                             {"intensity", l.intensity},
                             {"range", l.rangeMetres},
                             {"radius", l.radiusMetres},
                             {"direction", v3(l.direction)},
                             {"angle", l.outerAngleDeg},
                             {"inner_angle", l.innerAngleDeg}});
  }
  return j.dump(2) + "\n";
}

bool usesMaterialTextures(const Scene& s) {
  if (!s.terrain.albedo) return true;
  return std::any_of(s.materials.begin(), s.materials.end(),
                     [](const MaterialDesc& m) { return m.texture != 0; });
}

double LightDesc::effectiveRange() const {
  if (rangeMetres > 0.0) return rangeMetres;
  const double peak = intensity * std::max({colour.x, colour.y, colour.z});
  return std::max(std::sqrt(peak / 1e-3), 1e-3);
}

Scene loadScene(const std::string& path, const std::vector<std::string>& sets) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such scene file");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, expected a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string base = fs::path(path).parent_path().string();
  return parseScene(ss.str(), path, base.empty() ? "." : base, sets);
}

}  // namespace terra
