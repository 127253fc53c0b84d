// The code's structure, as tests: the layers include only downwards and only GL-facing
// files include GL; every enum of the scene format round-trips through its one name
// table and the scene writer; the CPU preparation step and the atomic writer do what
// their headers promise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/prepare_scene.h"
#include "render/terrain_asset.h"
#include "scene/enums.h"
#include "scene/scene.h"
#include "sdf/sdf_scene.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Layers, IncludesPointDown) {
  // What each folder of src/ may include from the others: the layers of
  // docs/architecture.md. A folder always includes from itself.
  const std::map<std::string, std::set<std::string>> allowed = {
      {"core", {}},
      {"scene", {"core"}},
      {"terrain", {"core", "scene"}},
      {"sky", {"core", "scene"}},
      {"sdf", {"core", "scene", "terrain"}},
      {"gl", {"core"}},
      {"render", {"core", "scene", "terrain", "sky", "sdf", "gl"}},
      {"cli", {"core", "scene", "terrain", "sky", "sdf", "gl", "render"}},
      {"viewer", {"core", "scene", "terrain", "sky", "sdf", "gl", "render"}},
  };
  const std::regex include(R"re(^\s*#\s*include\s+"([a-z_]+)/[^"]+")re");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(test::sourcePath("src"))) {
    if (!e.is_regular_file()) continue;
    const std::string layer = e.path().parent_path().filename().string();
    ASSERT_TRUE(allowed.count(layer)) << "a folder the layer table does not know: " << layer;
    std::istringstream in(readText(e.path()));
    std::string line;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string to = m[1].str();
      if (to == layer || !allowed.count(to)) continue;  // own folder, or a path like ../../shaders
      EXPECT_TRUE(allowed.at(layer).count(to))
          << e.path().string() << " includes from " << to << ": " << line;
    }
    ++files;
  }
  EXPECT_GT(files, 50);
}

TEST(Layers, OnlyGlFacingCodeIncludesGl) {
  // GL declarations (glad, GLFW, OSMesa, EGL) only in src/gl, the renderer and the
  // viewer's window; the rest builds and is tested without a GL header in sight.
  const std::regex glInclude(
      R"re(^\s*#\s*include\s+[<"](gl/gl\.h|gl/objects\.h|glad/|GLFW/|GL/osmesa|EGL/))re");
  const std::set<std::string> glFacing = {"src/render/renderer.cpp", "src/render/reprojection.cpp",
                                          "src/viewer/viewer.cpp", "src/viewer/script.cpp"};
  for (const auto& e : fs::recursive_directory_iterator(test::sourcePath("src"))) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), test::sourcePath("")).string();
    if (rel.rfind("src/gl/", 0) == 0 || glFacing.count(rel)) continue;
    std::istringstream in(readText(e.path()));
    std::string line;
    while (std::getline(in, line))
      EXPECT_FALSE(std::regex_search(line, glInclude)) << rel << ": " << line;
  }
}

namespace {

// Every value of E written into the scene at key by set(scene, value), written out by
// sceneToJson and parsed back, comes back as itself.
template <typename E, typename Set, typename Get>
void expectRoundTrip(const std::string& base, Set set, Get get) {
  for (size_t i = 0; i < EnumNames<E>::names.size(); ++i) {
    const E value = E(i);
    EXPECT_STREQ(enumName(value), EnumNames<E>::names[i]);
    EXPECT_EQ(enumFromName<E>(enumName(value)), value);
    Scene s = parseScene(base, "a.json", ".");
    set(s, value);
    Scene back = parseScene(sceneToJson(s), "b.json", ".");
    EXPECT_EQ(get(back), value) << enumName(value);
  }
  EXPECT_FALSE(enumFromName<E>("no such value").has_value());
}

}  // namespace

TEST(Enums, EverySceneEnumRoundTripsThroughItsNameTable) {
  const std::string withObjects =
      R"({"materials": [{"name": "m"}], "objects": [{"type": "sphere"}, {"type": "box"}],
          "lights": [{"position": [0, 5, 0]}]})";
  expectRoundTrip<MarchMethod>(
      "{}", [](Scene& s, MarchMethod v) { s.render.method = v; },
      [](const Scene& s) { return s.render.method; });
  expectRoundTrip<ToneMap>(
      "{}", [](Scene& s, ToneMap v) { s.render.toneMap = v; },
      [](const Scene& s) { return s.render.toneMap; });
  expectRoundTrip<SkyType>(
      "{}",
      [](Scene& s, SkyType v) {
        s.sky.type = v;
        if (v == SkyType::Cubemap) s.sky.cubemap = "/nowhere/sky";  // a cube needs a source
      },
      [](const Scene& s) { return s.sky.type; });
  expectRoundTrip<MaterialType>(
      withObjects, [](Scene& s, MaterialType v) { s.materials[0].type = v; },
      [](const Scene& s) { return s.materials[0].type; });
  expectRoundTrip<MaterialTexture>(
      withObjects, [](Scene& s, MaterialTexture v) { s.materials[0].texture = v; },
      [](const Scene& s) { return s.materials[0].texture; });
  expectRoundTrip<SdfType>(
      withObjects, [](Scene& s, SdfType v) { s.objects[0].type = v; },
      [](const Scene& s) { return s.objects[0].type; });
  expectRoundTrip<SdfOp>(
      withObjects,
      [](Scene& s, SdfOp v) { s.objects[1].op = v; },  // the second object: the first opens
      [](const Scene& s) { return s.objects[1].op; });
  expectRoundTrip<LightType>(
      withObjects, [](Scene& s, LightType v) { s.lights[0].type = v; },
      [](const Scene& s) { return s.lights[0].type; });
}

TEST(Enums, SharedValuesComeFromTheIdFile) {
  // The enums the shaders see have the values of shaders/common/ids.glsl, and their
  // tables have one name per value.
  EXPECT_EQ(int(SdfType::Mandelbox), ids::kSdfMandelbox);
  EXPECT_EQ(EnumNames<SdfType>::names.size(), size_t(ids::kSdfTypeCount));
  EXPECT_EQ(int(SdfOp::SmoothIntersect), ids::kOpSmoothIntersect);
  EXPECT_EQ(EnumNames<SdfOp>::names.size(), size_t(ids::kOpCount));
  EXPECT_EQ(int(MaterialType::Glass), ids::kMaterialGlass);
  EXPECT_EQ(EnumNames<MaterialType>::names.size(), size_t(ids::kMaterialTypeCount));
  EXPECT_EQ(int(MaterialTexture::Snow), ids::kTextureSnow);
  EXPECT_EQ(kMaxSdfObjects, size_t(ids::kMaxSdfObjects));
  // The GLSL side reads the same file: no shader spells an SDF type as a number.
  const std::string scene = readText(test::sourcePath("shaders/sdf/scene.glsl"));
  EXPECT_EQ(scene.find("type == 0"), std::string::npos);
  EXPECT_NE(scene.find("kSdfMandelbulb"), std::string::npos);
}

TEST(PrepareScene, LoadingChangesNothingAndPreparingPlacesObjects) {
  // A flat plane at 120 m (no heightmap: height_range.x), a sphere on the ground and an
  // on-ground light 2 m above it.
  Scene s = parseScene(
      R"({"terrain": {"height_range": [120, 500]}, "render": {"method": "pom"},
          "objects": [{"type": "sphere", "radius": 3, "position": [10, 0, -4], "on_ground": true}],
          "lights": [{"position": [0, 2, 0], "on_ground": true}]})",
      "a.json", ".");
  const Scene authored = s;
  TerrainAsset terrain = loadTerrainAsset(s);
  EXPECT_EQ(terrain.heightfield.width, 2);
  EXPECT_FALSE(terrain.cones.has_value()) << "pom needs no cone map";
  EXPECT_EQ(s.objects[0].position, authored.objects[0].position) << "loading moved an object";
  SkyAsset sky;
  prepareScene(s, sky, terrain);
  EXPECT_NEAR(s.objects[0].position.y, 123.0, 1e-9);
  EXPECT_NEAR(s.lights[0].position.y, 122.0, 1e-9);
}

// The cache directory pointed at a folder for the life of the object, then put back.
class CacheDirFor {
 public:
  explicit CacheDirFor(const std::string& dir) {
    if (const char* d = std::getenv("TERRAMARCH_CACHE_DIR")) saved_ = d;
    setenv("TERRAMARCH_CACHE_DIR", dir.c_str(), 1);
  }
  ~CacheDirFor() {
    if (saved_)
      setenv("TERRAMARCH_CACHE_DIR", saved_->c_str(), 1);
    else
      unsetenv("TERRAMARCH_CACHE_DIR");
  }

 private:
  std::optional<std::string> saved_;
};

TEST(PrepareScene, AnAutoMethodBakesAConeMapOnceTheWorkPaysForIt) {
  test::TempDir dir;
  CacheDirFor cache(dir.file("cache"));
  const std::string map = dir.file("hills.png");
  test::writeHeightfieldPng16(map, test::randomHeightfield(17, 17, 4));
  Scene s = parseScene("{}", "a.json", ".");
  ASSERT_EQ(s.render.method, MarchMethod::Auto);
  s.terrain.heightmap = map;
  s.render.width = 64;
  s.render.height = 36;
  s.render.spp = 1;
  const auto coneFiles = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir.file("cache"), ec))
      n += e.path().filename().string().rfind("cones-", 0) == 0;
    return n;
  };

  // 16² cells: a bake pays from 20 * 256 = 5120 samples on, and each image is 2304. The
  // first two images rent maxmip (no bake, and the method needs none); the third's work
  // brings the sum past the price, and it bakes.
  ASSERT_LT(2 * 64 * 36, kConeBakeBreakEvenSamplesPerCell * 256);
  ASSERT_GE(3 * 64 * 36, kConeBakeBreakEvenSamplesPerCell * 256);
  for (int image = 1; image <= 2; ++image) {
    TerrainAsset rented = loadTerrainAsset(s);
    EXPECT_FALSE(rented.cones.has_value()) << "image " << image;
    EXPECT_TRUE(rented.maxMip.has_value());
    EXPECT_EQ(resolveMarchMethod(s.render.method, rented), MarchMethod::MaxMip);
    EXPECT_EQ(coneFiles(), 0) << "a bake that does not yet pay was made";
  }
  TerrainAsset bought = loadTerrainAsset(s);
  EXPECT_TRUE(bought.cones.has_value());
  EXPECT_FALSE(bought.coneFromCache);
  EXPECT_TRUE(bought.maxMip.has_value()) << "cone hands long rays to the pyramid";
  EXPECT_EQ(resolveMarchMethod(s.render.method, bought), MarchMethod::Cone);
  EXPECT_EQ(coneFiles(), 1);
  EXPECT_EQ(s.render.method, MarchMethod::Auto) << "loading changed the scene";

  // From then on the cache holds it, for free.
  TerrainAsset cached = loadTerrainAsset(s);
  EXPECT_TRUE(cached.coneFromCache);
  SkyAsset sky;
  Scene prepared = s;
  prepareScene(prepared, sky, cached);
  EXPECT_EQ(prepared.render.method, MarchMethod::Cone);

  // Work known to be long (the viewer's) bakes on the first load.
  Scene other = s;
  other.terrain.heightmap = dir.file("other.png");
  test::writeHeightfieldPng16(other.terrain.heightmap, test::randomHeightfield(33, 33, 5));
  TerrainAsset viewer = loadTerrainAsset(other, std::nullopt, kUnboundedWork);
  EXPECT_TRUE(viewer.cones.has_value());
  EXPECT_EQ(resolveMarchMethod(other.render.method, viewer), MarchMethod::Cone);

  // A named method is itself, and loads what it needs whatever the work.
  Scene pom = other;
  pom.render.method = MarchMethod::Pom;
  TerrainAsset pomAsset = loadTerrainAsset(pom, std::nullopt, kUnboundedWork);
  EXPECT_FALSE(pomAsset.cones.has_value());
  EXPECT_EQ(resolveMarchMethod(pom.render.method, pomAsset), MarchMethod::Pom);

  // A map wider than kAutoConeMaxSamples is never baked by auto, however long the work.
  Scene wide = s;
  wide.terrain.heightmap = dir.file("wide.png");
  Heightfield strip = makeFlatHeightfield(kAutoConeMaxSamples + 1, 2, 0.25f);
  strip.rehash();
  test::writeHeightfieldPng16(wide.terrain.heightmap, strip);
  TerrainAsset wideAsset = loadTerrainAsset(wide, std::nullopt, kUnboundedWork);
  EXPECT_FALSE(wideAsset.cones.has_value());
  EXPECT_EQ(resolveMarchMethod(wide.render.method, wideAsset), MarchMethod::MaxMip);
}

TEST(PrepareScene, AnAutoSunTakesTheSkysDirection) {
  Scene s = parseScene(R"({"sun": {"direction": "auto"}, "sky": {"rotation": 90}})", "a.json", ".");
  SkyAsset sky;
  sky.foundSunDirection = glm::dvec3(0.0, 0.6, 0.8);
  resolveAutoSun(s, sky);
  // The sky's frame turned by 90 degrees about +y: its +z is the world's -x... or +x,
  // as worldFromSkyFrame says; the height is kept.
  EXPECT_NEAR(s.sun.direction.y, 0.6, 1e-12);
  EXPECT_NEAR(glm::length(s.sun.direction), 1.0, 1e-12);
  EXPECT_EQ(s.sun.direction, worldFromSkyFrame(s, *sky.foundSunDirection));
  EXPECT_GT(std::abs(s.sun.direction.x), 0.79);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  test::TempDir dir;
  const std::string path = dir.file("out.json");
  writeFileAtomically(path, std::string("old\n"));
  EXPECT_THROW(writeFileAtomically(path,
                                   [](const std::string& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw InputError("x", "failed half way");
                                   }),
               InputError);
  EXPECT_EQ(readText(path), "old\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1) << "the temporary file was left behind";
  EXPECT_THROW(writeFileAtomically(dir.file("no/such/folder/x.json"), std::string("x")),
               InputError);
  EXPECT_THROW(writeFileAtomically(dir.path().string(), std::string("x")), InputError);
  writeFileAtomically(path, std::string("new\n"));
  EXPECT_EQ(readText(path), "new\n");
}

TEST(AtomicFile, CacheFilesRoundTripAndRefuseAShortRead) {
  test::TempDir dir;
  const std::string path = dir.file("deep/er/cache.bin");
  const std::vector<float> data = {1.0f, 2.0f, 3.0f};
  ASSERT_TRUE(writeCacheFile(path, data.data(), data.size() * sizeof(float)));
  std::vector<float> back(3);
  ASSERT_TRUE(readCacheFile(path, back.data(), back.size() * sizeof(float)));
  EXPECT_EQ(back, data);
  std::vector<float> longer(4);
  EXPECT_FALSE(readCacheFile(path, longer.data(), longer.size() * sizeof(float)));
  std::vector<float> shorter(2);
  EXPECT_FALSE(readCacheFile(path, shorter.data(), shorter.size() * sizeof(float)));
}

TEST(LargeMaps, ResamplingToFitKeepsTheSurfaceAndItsCorners) {
  Heightfield hf = test::randomHeightfield(41, 29, 8);
  const Heightfield same = resampleToFit(hf, 64);
  EXPECT_EQ(same.width, 41) << "a map that fits is left alone";
  const Heightfield small = resampleToFit(hf, 16);
  ASSERT_LE(std::max(small.width, small.height), 16);
  ASSERT_GE(std::min(small.width, small.height), 2);
  EXPECT_EQ(small.at(0, 0), hf.at(0, 0));
  EXPECT_NEAR(small.at(small.width - 1, small.height - 1), hf.at(40, 28), 1e-6);
  // Every new sample lies on the old bilinear surface, the same world extent mapped.
  TerrainDesc desc;
  desc.sizeMetres = {400.0, 280.0};
  const TerrainFrame before = TerrainFrame::from(desc, hf), after = TerrainFrame::from(desc, small);
  for (int z = 0; z < small.height; ++z)
    for (int x = 0; x < small.width; ++x) {
      const double wx = after.minCorner.x + x * after.cellMetres.x;
      const double wz = after.minCorner.y + z * after.cellMetres.y;
      EXPECT_NEAR(after.worldHeight(small.at(x, z)), surfaceHeight(hf, before, wx, wz), 1e-3);
    }
}
