// Scene parsing: defaults, every error names the file (or --set) and the key path, and
// the documentation lists every key the parser reads.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "scene/enums.h"
#include "scene/scene.h"
#include "scene/shot_list.h"
#include "sdf/sdf_scene.h"
#include "test_util.h"

using namespace terra;

namespace {

std::string errorOf(const std::string& text, const SceneOverrides& sets = {}) {
  try {
    parseScene(text, "scenes/x.json", "scenes", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Checks past the reader's: those that need the objects' shapes (sdf/sdf_scene.h).
std::string validationErrorOf(const std::string& text, const SceneOverrides& sets = {}) {
  try {
    validateObjects(parseScene(text, "scenes/x.json", "scenes", sets));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Scene, EmptyObjectGivesDefaults) {
  Scene s = parseScene("{}", "scenes/x.json", "scenes");
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.render.method, MarchMethod::Auto);
  EXPECT_EQ(s.render.width, 960);
  EXPECT_TRUE(s.terrain.heightmap.empty());
  EXPECT_NEAR(glm::length(s.sun.direction), 1.0, 1e-12);
}

TEST(Scene, CommentsAreAllowed) {
  Scene s = parseScene("// a comment\n{ /* block */ \"render\": {\"spp\": 7} // trailing\n}",
                       "a.json", ".");
  EXPECT_EQ(s.render.spp, 7);
}

TEST(Scene, WrongTypeNamesFileAndKeyPath) {
  EXPECT_EQ(errorOf(R"({"terrain": {"size": "big"}})"),
            "scenes/x.json: terrain.size: expected array of 2 numbers, got string");
  EXPECT_EQ(errorOf(R"({"camera": {"fov": "wide"}})"),
            "scenes/x.json: camera.fov: expected number, got string");
  EXPECT_EQ(errorOf(R"({"render": {"spp": 1.5}})"),
            "scenes/x.json: render.spp: expected integer, got 1.5");
}

TEST(Scene, UnknownKeysAreErrors) {
  EXPECT_EQ(errorOf(R"({"terrain": {"heigth_range": [0, 1]}})"),
            "scenes/x.json: terrain.heigth_range: unknown key");
  EXPECT_EQ(errorOf(R"({"lamps": []})"), "scenes/x.json: lamps: unknown key");
}

TEST(Scene, UnderscoreKeysAreComments) {
  EXPECT_NO_THROW(parseScene(R"({"_note": "hi", "render": {"_why": 1}})", "a.json", "."));
}

TEST(Scene, RangesAreChecked) {
  EXPECT_EQ(errorOf(R"({"render": {"width": 0}})"),
            "scenes/x.json: render.width: value 0 is out of range [1, 16384]");
  EXPECT_EQ(
      errorOf(R"({"render": {"method": "magic"}})"),
      "scenes/x.json: render.method: unknown value 'magic', expected one of: cone, pom, linear, "
      "maxmip, relaxed, relaxed_binary, auto");
  EXPECT_EQ(errorOf(R"({"sun": {"direction": [0, 0, 0]}})"),
            "scenes/x.json: sun.direction: direction must not be zero");
  EXPECT_EQ(errorOf(R"({"terrain": {"height_range": [5, 1]}})"),
            "scenes/x.json: terrain.height_range: expected [min, max] with min <= max");
}

TEST(Scene, MalformedJsonNamesFileAndPosition) {
  std::string e = errorOf("{\"render\": {\"spp\": 4,,}}");
  EXPECT_EQ(e.rfind("scenes/x.json: malformed JSON: parse error at line 1", 0), 0u) << e;
}

TEST(Scene, SetOverridesUseTheSameKeysAndChecks) {
  Scene s = parseScene(R"({"render": {"spp": 2}})", "scenes/x.json", "scenes",
                       {"render.spp=9", "camera.position=[1,2,3]", "render.method=pom"});
  EXPECT_EQ(s.render.spp, 9);
  EXPECT_EQ(s.camera.position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.render.method, MarchMethod::Pom);
  EXPECT_EQ(errorOf("{}", {"render.sp=4"}), "--set render.sp: render.sp: unknown key");
  EXPECT_EQ(errorOf("{}", {"render.spp=many"}),
            "--set render.spp: render.spp: expected integer, got string");
  EXPECT_EQ(errorOf("{}", {"render.spp"}), "--set render.spp: expected key.path=value");
}

TEST(Scene, PathsResolveAgainstSceneFileButSetPathsAgainstCwd) {
  Scene a =
      parseScene(R"({"terrain": {"heightmap": "../textures/h.png"}})", "scenes/x.json", "scenes");
  EXPECT_EQ(a.terrain.heightmap, "textures/h.png");
  Scene b = parseScene("{}", "scenes/x.json", "scenes", {"terrain.heightmap=maps/h.png"});
  EXPECT_EQ(b.terrain.heightmap, "maps/h.png");
}

TEST(Scene, MissingSceneFileIsAnInputError) {
  try {
    loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.json: no such scene file");
  }
}

TEST(Scene, EveryKeyIsDocumented) {
  std::set<std::string> keys;
  // One material and one object, so that the keys of array elements are read too.
  parseScene(R"({"materials": [{"name": "m"}], "objects": [{"material": "m"}]})", "a.json", ".", {},
             &keys);
  ASSERT_GT(keys.size(), 20u);
  std::ifstream in(test::sourcePath("docs/scene-format.md"));
  ASSERT_TRUE(in) << "docs/scene-format.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : keys)
    EXPECT_NE(doc.find("`" + k + "`"), std::string::npos) << k << " is not documented";
}

// Every shipped scene parses, and every shipped shot list (scenes/shots/) with every
// shot's scene under its overrides.
TEST(Scene, ShippedScenesAndShotListsParse) {
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(test::sourcePath("scenes"))) {
    if (entry.path().extension() != ".json") continue;
    if (entry.path().parent_path().filename() == "shots") {
      const ShotList list = loadShotList(entry.path().string());
      EXPECT_FALSE(list.shots.empty()) << entry.path();
      for (const Shot& shot : list.shots)
        EXPECT_NO_THROW(loadScene(shot.scenePath, shot.sets)) << entry.path() << " " << shot.name;
      continue;
    }
    EXPECT_NO_THROW(loadScene(entry.path().string())) << entry.path();
  }
}

TEST(Scene, SerialisedSceneParsesBackToTheSame) {
  Scene a = parseScene(R"({"camera": {"position": [1, 2, 3], "yaw": 33, "pitch": -7, "fov": 61},
    "terrain": {"size": [100, 200], "height_range": [-5, 50]},
    "sun": {"direction": [0, 1, 1], "intensity": 2.5}, "sky": {"type": "gradient", "rotation": 12},
    "fog": {"density": 0.001}, "render": {"width": 320, "height": 200, "spp": 9, "method": "pom", "steps": 77}})",
                       "a.json", ".");
  Scene b = parseScene(sceneToJson(a), "b.json", ".");
  EXPECT_EQ(b.camera.position, a.camera.position);
  EXPECT_DOUBLE_EQ(b.camera.yawDeg, a.camera.yawDeg);
  EXPECT_DOUBLE_EQ(b.camera.pitchDeg, a.camera.pitchDeg);
  EXPECT_DOUBLE_EQ(b.camera.fovYDeg, a.camera.fovYDeg);
  EXPECT_EQ(b.terrain.sizeMetres, a.terrain.sizeMetres);
  EXPECT_EQ(b.terrain.heightRangeMetres, a.terrain.heightRangeMetres);
  EXPECT_EQ(b.terrain.materialTextures, a.terrain.materialTextures);
  EXPECT_NEAR(glm::length(b.sun.direction - a.sun.direction), 0.0, 1e-12);
  EXPECT_EQ(b.sky.type, a.sky.type);
  EXPECT_DOUBLE_EQ(b.sky.rotationDeg, 12.0);
  EXPECT_DOUBLE_EQ(b.fog.densityPerMetre, 0.001);
  EXPECT_EQ(b.render.method, MarchMethod::Pom);
  EXPECT_EQ(b.render.steps, 77);
  EXPECT_EQ(b.render.spp, 9);

  Scene c = parseScene(
      R"({"materials": [{"name": "g", "type": "glass", "ior": 1.33}, {"name": "m", "type": "metal"}],
      "objects": [{"type": "torus", "radius": 3, "tube": 0.5, "material": "g", "rotation": [10, 20, 30]},
                  {"type": "round_box", "size": [1, 2, 3], "rounding": 0.2, "op": "smooth_union", "blend": 0.5,
                   "material": "m"}, {"type": "menger", "iterations": 3, "scale": 4}]})",
      "c.json", ".");
  Scene d = parseScene(sceneToJson(c), "d.json", ".");
  ASSERT_EQ(d.objects.size(), 3u);
  ASSERT_EQ(d.materials.size(), 2u);
  EXPECT_EQ(d.materials[0].type, MaterialType::Glass);
  EXPECT_DOUBLE_EQ(d.materials[0].ior, 1.33);
  EXPECT_DOUBLE_EQ(d.objects[0].radiusMetres, 3.0);
  EXPECT_DOUBLE_EQ(d.objects[0].tubeMetres, 0.5);
  EXPECT_EQ(d.objects[0].rotationDeg, glm::dvec3(10, 20, 30));
  EXPECT_DOUBLE_EQ(d.objects[1].roundingMetres, 0.2);
  EXPECT_EQ(d.objects[1].op, SdfOp::SmoothUnion);
  EXPECT_EQ(d.objects[1].material, 1);
  EXPECT_EQ(d.objects[2].type, SdfType::Menger);
  EXPECT_EQ(d.objects[2].iterations, 3);
  EXPECT_DOUBLE_EQ(d.objects[2].scale, 4.0);

  // The landscape's layers and looks.
  Scene e =
      parseScene(R"({"terrain": {"edge": "void", "colour_map": "map.png", "colour_map_weight": 0.4,
      "water_level": -3.5, "water_absorption": [1, 2, 3], "water_colour": [0.1, 0.2, 0.3], "water_waves": 0.5},
      "sun": {"through_atmosphere": true}, "atmosphere": {"aerial_perspective": false, "density": 2.5},
      "render": {"tonemap": "agx", "auto_exposure": true}})",
                 "e.json", "/data");
  Scene f = parseScene(sceneToJson(e), "f.json", ".");
  EXPECT_EQ(f.terrain.edge, TerrainEdge::Void);
  EXPECT_EQ(f.terrain.colourMap, e.terrain.colourMap);
  EXPECT_EQ(std::filesystem::path(f.terrain.colourMap), std::filesystem::path("/data/map.png"));
  EXPECT_DOUBLE_EQ(f.terrain.colourMapWeight, 0.4);
  ASSERT_TRUE(f.terrain.waterLevelMetres.has_value());
  EXPECT_DOUBLE_EQ(*f.terrain.waterLevelMetres, -3.5);
  EXPECT_EQ(f.terrain.waterAbsorptionPerMetre, glm::dvec3(1, 2, 3));
  EXPECT_EQ(f.terrain.waterColour, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(f.terrain.waveStrength, 0.5);
  EXPECT_TRUE(f.sun.throughAtmosphere);
  EXPECT_FALSE(f.atmosphere.aerialPerspective);
  EXPECT_DOUBLE_EQ(f.atmosphere.density, 2.5);
  EXPECT_EQ(f.render.toneMap, ToneMap::Agx);
  EXPECT_TRUE(f.render.autoExposure);
  EXPECT_FALSE(parseScene("{}", "g.json", ".").terrain.waterLevelMetres.has_value());
}

TEST(Scene, ObjectsAndMaterialsAreCheckedWithIndexedKeyPaths) {
  Scene s = parseScene(R"({"materials": [{"name": "gold", "type": "metal", "roughness": 0.2}],
      "objects": [{"type": "torus", "radius": 3, "tube": 0.5, "material": "gold", "on_ground": true},
                  {"type": "box", "size": [1, 2, 3], "op": "smooth_subtract", "blend": 0.5}]})",
                       "a.json", ".");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].type, SdfType::Torus);
  EXPECT_DOUBLE_EQ(s.objects[0].tubeMetres, 0.5);
  EXPECT_TRUE(s.objects[0].onGround);
  EXPECT_EQ(s.objects[1].op, SdfOp::SmoothSubtract);
  EXPECT_EQ(s.materials[size_t(s.objects[0].material)].type, MaterialType::Metal);
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere"}, {"type": "blob"}]})"),
            "scenes/x.json: objects[1].type: unknown value 'blob', expected one of: sphere, box, "
            "round_box, torus, "
            "capsule, cylinder, cone, hex_prism, menger, mandelbulb, mandelbox");
  EXPECT_EQ(errorOf(R"({"objects": [{"radius": "big"}]})"),
            "scenes/x.json: objects[0].radius: expected number, got string");
  EXPECT_EQ(errorOf(R"({"objects": [{"colour": 1}]})"),
            "scenes/x.json: objects[0].colour: unknown key");
  EXPECT_EQ(errorOf(R"({"objects": [{"material": "nope"}]})"),
            "scenes/x.json: objects[0].material: no material named 'nope'");
  EXPECT_EQ(errorOf(R"({"objects": 3})"),
            "scenes/x.json: objects: expected array of objects, got number");
}

TEST(Scene, LightsRepetitionAndTexturesRoundTripAndAreChecked) {
  Scene a = parseScene(
      R"({"sun": {"shadow_softness": 0}, "materials": [{"name": "s", "texture": "rock", "texture_scale": 0.5}],
          "objects": [{"type": "cylinder", "radius": 0.5, "height": 4,
                       "repeat_count": [5, 1, 2], "repeat_spacing": [3, 0, 2]}],
          "lights": [{"type": "spot", "position": [1, 2, 3], "direction": [0, -2, 0],
                      "angle": 25, "inner_angle": 10, "intensity": 50, "colour": [1, 0.5, 0.2],
                      "radius": 0.3, "range": 12},
                     {"position": [0, 5, 0]}]})",
      "a.json", ".");
  Scene b = parseScene(sceneToJson(a), "b.json", ".");
  EXPECT_EQ(b.sun.shadowAngularRadiusDeg, 0.0);
  ASSERT_EQ(b.lights.size(), 2u);
  EXPECT_EQ(b.lights[0].type, LightType::Spot);
  EXPECT_EQ(b.lights[0].direction, glm::dvec3(0, -1, 0));
  EXPECT_DOUBLE_EQ(b.lights[0].outerAngleDeg, 25.0);
  EXPECT_DOUBLE_EQ(b.lights[0].innerAngleDeg, 10.0);
  EXPECT_DOUBLE_EQ(b.lights[0].effectiveRange(), 12.0);
  EXPECT_EQ(b.lights[1].type, LightType::Point);
  // The automatic range: where intensity / d^2 falls to 1e-3.
  EXPECT_NEAR(b.lights[1].effectiveRange(), std::sqrt(100.0 / 1e-3), 1e-9);
  EXPECT_EQ(b.objects[0].repeatCount, glm::ivec3(5, 1, 2));
  EXPECT_EQ(b.objects[0].repeatSpacingMetres, glm::dvec3(3, 0, 2));
  EXPECT_EQ(b.materials[0].texture, MaterialTexture::Rock);
  EXPECT_DOUBLE_EQ(b.materials[0].textureTileMetres, 0.5);
  EXPECT_TRUE(usesMaterialTextures(b));

  EXPECT_EQ(
      validationErrorOf(R"({"objects": [{"type": "sphere", "radius": 1, "repeat_count": [3, 1, 1],
                                     "repeat_spacing": [1.5, 0, 0]}]})"),
      "scenes/x.json: objects[0].repeat_spacing: copies would overlap: at least 2 m "
      "needed along x, got 1.5");
  EXPECT_EQ(errorOf(R"({"objects": [{"repeat_count": [2.5, 1, 1]}]})"),
            "scenes/x.json: objects[0].repeat_count: expected whole numbers 1 … 1024, got 2.5");
  EXPECT_EQ(errorOf(R"({"objects": [{"repeat_spacing": [-1, 0, 0]}]})"),
            "scenes/x.json: objects[0].repeat_spacing: spacings must not be negative");
  EXPECT_EQ(errorOf(R"({"lights": [{"type": "area"}]})"),
            "scenes/x.json: lights[0].type: unknown value 'area', expected one of: point, spot");
  EXPECT_EQ(errorOf(R"({"lights": [{"type": "spot", "direction": [0, 0, 0]}]})"),
            "scenes/x.json: lights[0].direction: direction must not be zero");
  EXPECT_EQ(errorOf(R"({"lights": [{"angle": 30, "inner_angle": 40}]})"),
            "scenes/x.json: lights[0].inner_angle: value 40 is out of range [0, 30]");
  EXPECT_EQ(errorOf(R"({"materials": [{"name": "m", "texture": "wood"}]})"),
            "scenes/x.json: materials[0].texture: unknown value 'wood', expected one of: none, "
            "rock, grass, snow");
}

TEST(Scene, SetReachesIntoArraysAndErrorsNameTheSetOrTheOption) {
  const std::string text = R"({"objects": [{"type": "sphere"}, {"type": "box"}]})";
  Scene s = parseScene(text, "scenes/x.json", "scenes", {"objects[1].scale=2.5"});
  EXPECT_DOUBLE_EQ(s.objects[1].scale, 2.5);
  EXPECT_DOUBLE_EQ(s.objects[0].scale, 1.0);
  EXPECT_EQ(errorOf(text, {"objects[0].radius=-1"}),
            "--set objects[0].radius: objects[0].radius: value -1 is out of range [0, 1e+07]");
  EXPECT_EQ(errorOf(text, {"objects[2].radius=1"}),
            "--set objects[2].radius=1: 'objects' has no element 2");
  EXPECT_EQ(errorOf(text, {"objects[x].radius=1"}),
            "--set objects[x].radius=1: expected key[index] in 'objects[x]'");
  // An option that stands for a key is named as itself.
  EXPECT_EQ(errorOf("{}", {SceneOverride("render.spp=0", "--spp")}),
            "--spp: render.spp: value 0 is out of range [1, 4096]");
}
