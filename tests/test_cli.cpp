// The command line as a user meets it: renders, stats, EXR metadata, AOVs, raw
// heightmaps and convert; a failed render leaves the old output alone; internal failures
// exit 1; both backends render the same image. The bad-input catalogue (exit 2, one line
// naming the culprit, nothing written) is tests/stress/test_bad_input.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/image_io.h"
#include "scene/scene.h"
#include "terrain/heightfield.h"
#include "cli_util.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

int lines(const std::string& s) {
  return test::lineCount(s);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = dir_.file("s.json");
    std::ofstream(scene_) << R"({"terrain": {"heightmap": ")"
                          << test::sourcePath("textures/hills_1025.png")
                          << R"(", "size": [4096, 4096], "height_range": [0, 400]},
      "camera": {"position": [0, 600, 1800], "look_at": [0, 100, 0]},
      "render": {"width": 64, "height": 36, "spp": 1}})";
  }
  // Runs a command that must fail with status 2 and leave out.png absent.
  void expectInputError(const std::string& args, const std::string& needle) {
    const std::string out = dir_.file("out.png");
    CliRun r = runCli(args + " -o " + out);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  test::TempDir dir_;
  std::string scene_;
};

}  // namespace

TEST_F(Cli, RendersPngWithStats) {
  const std::string out = dir_.file("a.png"), stats = dir_.file("a.json");
  CliRun r =
      runCli("render " + scene_ + " -o " + out + " --stats " + stats + " --width 48 --height 30");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos);  // says where it wrote
  Image img = readImage(out);
  EXPECT_EQ(img.width, 48);
  EXPECT_EQ(img.height, 30);
  std::ifstream in(stats);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* key : {"\"width\"", "\"height\"", "\"spp\"", "\"backend\"", "\"gl_renderer\"",
                          "\"method\"", "\"frame_ms\"", "\"wall_ms\"", "\"steps_mean\"",
                          "\"steps_max\"", "\"nan_pixels\"", "\"defines\""})
    EXPECT_NE(ss.str().find(key), std::string::npos) << key;
  for (auto& e : fs::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "leftover " << e.path();
}

TEST_F(Cli, BackendsAgreeWithinOneStep) {
  const std::string a = dir_.file("osmesa.png"), b = dir_.file("egl.png");
  ASSERT_EQ(runCli("render " + scene_ + " -o " + a + " --backend osmesa -q").status, 0);
  CliRun r = runCli("render " + scene_ + " -o " + b + " --backend egl -q");
  ASSERT_EQ(r.status, 0) << r.err;
  Image ia = readImage(a), ib = readImage(b);
  ASSERT_EQ(ia.pixels.size(), ib.pixels.size());
  for (size_t i = 0; i < ia.pixels.size(); ++i)
    ASSERT_LE(std::abs(ia.pixels[i] - ib.pixels[i]), 1.0f / 255 + 1e-6f);
}

TEST_F(Cli, ExrIsLinearWithMetadata) {
  const std::string out = dir_.file("a.exr");
  ASSERT_EQ(runCli("render " + scene_ + " -o " + out + " -q").status, 0);
  ImageFileInfo info;
  Image img = readImage(out, &info);
  EXPECT_TRUE(info.isFloat);
  EXPECT_EQ(img.channels, 3);
}

TEST_F(Cli, FailedRenderDoesNotClobberOldOutput) {
  const std::string out = dir_.file("out.png");
  ASSERT_EQ(runCli("render " + scene_ + " -o " + out + " -q").status, 0);
  const auto before = fs::file_size(out);
  const auto mtime = fs::last_write_time(out);
  CliRun r = runCli("render " + scene_ + " -o " + out +
                    " --set terrain.heightmap=" + dir_.file("gone.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(fs::file_size(out), before);
  EXPECT_EQ(fs::last_write_time(out), mtime);
}

TEST_F(Cli, ShaderCompileErrorExitsOneWithFileAndLine) {
  // Copies of the shaders with an error in a known line of an included file: a syntax
  // error, and an undeclared name, which Mesa reports against source string 0 whatever
  // the #line said (gl/shader_source.h).
  const std::pair<std::string, std::string> errors[] = {
      {"lighting/fog.glsl", "this is not glsl;"},
      {"terrain/heightfield.glsl", "float notDeclaredHere() { return undeclaredName; }"}};
  for (const auto& [file, text] : errors) {
    SCOPED_TRACE(file);
    test::TempDir shaders;
    fs::copy(test::sourcePath("shaders"), shaders.path(), fs::copy_options::recursive);
    {
      std::ofstream f(shaders.file(file), std::ios::app);
      f << "\n" << text << "\n";
    }
    std::ifstream in(shaders.file(file));
    const int badLine = lines(std::string(std::istreambuf_iterator<char>(in), {}));
    CliRun r = runCli("render " + scene_ + " -o " + dir_.file("x.png") + " --set fog.density=0.001",
                      "TERRAMARCH_SHADER_DIR=" + shaders.path().string());
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(file + ":" + std::to_string(badLine) + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("HAS_FOG 1"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_.file("x.png")));
  }
}

TEST_F(Cli, NoGLContextExitsOne) {
  CliRun r = runCli("render " + scene_ + " -o " + dir_.file("x.png"),
                    "TERRAMARCH_OSMESA_LIBRARY=/nonexistent/libOSMesa.so");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("OSMesa"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_.file("x.png")));
}

TEST_F(Cli, HelpAndUnknownCommand) {
  CliRun h = runCli("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("terramarch render"), std::string::npos);
  EXPECT_EQ(runCli("paint").status, 2);
}

TEST_F(Cli, AccuracyReportsHolesAndDepthError) {
  const std::string json = dir_.file("acc.json"), img = dir_.file("err.png");
  CliRun r = runCli("accuracy " + scene_ + " --json " + json + " --image " + img);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(json);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* key : {"\"holes\": 0", "\"false_hits\": 0", "\"depth_error_max_texels\"",
                          "\"depth_error_mean_relative\"", "\"reference_hits\""})
    EXPECT_NE(ss.str().find(key), std::string::npos) << key << " in " << ss.str();
  EXPECT_TRUE(fs::exists(img));
  EXPECT_EQ(runCli("accuracy " + scene_).status, 2);  // --json is required
}

// A raw 16-bit heightmap, as an engine exports it (129^2, little-endian): rendered with
// nothing but its path; a wrong raw_size is refused by key and file.
TEST_F(Cli, RawHeightmapsRenderAndAWrongSizeIsNamed) {
  {
    std::ofstream raw(dir_.file("engine.r16"), std::ios::binary);
    for (int z = 0; z < 129; ++z)
      for (int x = 0; x < 129; ++x) {
        const auto v = uint16_t(32768 + 20000 * std::sin(x * 0.1) * std::cos(z * 0.07));
        const unsigned char b[2] = {static_cast<unsigned char>(v & 0xff),
                                    static_cast<unsigned char>(v >> 8)};
        raw.write(reinterpret_cast<const char*>(b), 2);
      }
  }
  const std::string out = dir_.file("raw.png"), stats = dir_.file("raw.json");
  CliRun r = runCli("render " + scene_ + " --set terrain.heightmap=" + dir_.file("engine.r16") +
                    " -o " + out + " --stats " + stats + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  std::stringstream ss;
  ss << std::ifstream(stats).rdbuf();
  EXPECT_NE(ss.str().find("engine.r16"), std::string::npos);
  EXPECT_NE(ss.str().find("\"nan_pixels\": 0"), std::string::npos);
  expectInputError("render " + scene_ + " --set terrain.heightmap=" + dir_.file("engine.r16") +
                       " --set terrain.raw_size=[128,129]",
                   "engine.r16: terrain.raw_size 128x129 needs 33024 bytes");
  expectInputError("render " + scene_ + " --set terrain.raw_size=[2.5,3]", "terrain.raw_size");
  expectInputError("render " + scene_ + " --set terrain.raw_byte_order=middle",
                   "terrain.raw_byte_order");
}

// The committed real DEM (tests/data/dem/SOURCE.md) renders with nothing but its path:
// GDAL's metres, its filled no-data counted in --stats, and exact against the reference.
TEST_F(Cli, TheCommittedRealDemRendersExactlyWithItsNoDataCounted) {
  const std::string scene = test::sourcePath("scenes/tests/luxembourg.json");
  const std::string out = dir_.file("lux.png"), stats = dir_.file("lux.json");
  CliRun r = runCli("render " + scene + " -o " + out + " --stats " + stats + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("3942 no-data samples filled"), std::string::npos) << r.err;
  std::stringstream ss;
  ss << std::ifstream(stats).rdbuf();
  EXPECT_NE(ss.str().find("\"heightmap_no_data_filled\": 3942"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("\"nan_pixels\": 0"), std::string::npos);
  const std::string json = dir_.file("acc.json");
  r = runCli("accuracy " + scene + " --json " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  std::stringstream acc;
  acc << std::ifstream(json).rdbuf();
  for (const char* key : {"\"holes\": 0,", "\"false_hits\": 0,"})
    EXPECT_NE(acc.str().find(key), std::string::npos) << key << " in " << acc.str();
  const std::string depthKey = "\"depth_error_max_texels\": ";
  const size_t at = acc.str().find(depthKey);
  ASSERT_NE(at, std::string::npos) << acc.str();
  EXPECT_LT(std::stod(acc.str().substr(at + depthKey.size())), 0.05);  // the suite's tolerance
}

// An EXR's pixels as floats, and the value of a named channel at a pixel.
struct ExrChannels {
  OIIO::ImageSpec spec;
  std::vector<float> px;
  float at(int x, int y, const std::string& name) const {
    const auto it = std::find(spec.channelnames.begin(), spec.channelnames.end(), name);
    EXPECT_NE(it, spec.channelnames.end()) << name;
    const int c = int(it - spec.channelnames.begin());
    return px[(size_t(y) * spec.width + x) * spec.nchannels + c];
  }
};

ExrChannels readExrChannels(const std::string& path) {
  ExrChannels e;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  if (!in) return e;
  e.spec = in->spec();
  e.px.resize(size_t(e.spec.width) * e.spec.height * e.spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, e.px.data()));
  return e;
}

// AOVs read back by name, against what a flat plane 100 m below a camera looking
// straight down must give at the centre pixel (odd sizes: its ray is the view axis),
// and a sphere's ids; every channel OpenImageIO lists is one the docs name.
TEST_F(Cli, AovsAreNamedChannelsWithKnownAnswers) {
  const std::string scene = dir_.file("aov.json");
  std::ofstream(scene) << R"({
    "camera": {"position": [0, 100, 0], "yaw": 0, "pitch": -90, "fov": 40},
    "terrain": {"albedo": [0.3, 0.4, 0.5], "size": [4000, 4000]},
    "materials": [{"name": "red", "type": "diffuse", "albedo": [0.8, 0.1, 0.1]}],
    "objects": [{"type": "sphere", "radius": 6, "position": [20, 6, 0], "material": "red"}],
    "render": {"width": 33, "height": 19, "spp": 1}})";
  const std::string out = dir_.file("aov.exr");
  CliRun r = runCli("render " + scene + " -o " + out + " -q --aov z,n,p,steps,id,albedo");
  ASSERT_EQ(r.status, 0) << r.err;
  const ExrChannels exr = readExrChannels(out);
  auto at = [&](int x, int y, const std::string& name) { return exr.at(x, y, name); };
  EXPECT_EQ(exr.spec.nchannels, 16);
  const int cx = 16, cy = 9;
  EXPECT_NEAR(at(cx, cy, "Z"), 100.0f, 1e-3f);
  EXPECT_NEAR(at(cx, cy, "N.y"), 1.0f, 1e-4f);
  EXPECT_NEAR(at(cx, cy, "P.y"), -100.0f, 1e-3f);
  EXPECT_NEAR(at(cx, cy, "P.x"), 0.0f, 1e-3f);
  EXPECT_GE(at(cx, cy, "steps"), 1.0f);
  EXPECT_EQ(at(cx, cy, "objectId"), -1.0f);  // the terrain
  EXPECT_NEAR(at(cx, cy, "albedo.G"), 0.4f, 1e-6f);
  // The sphere, 20 m east: seen straight down, its top is 88 m away at the pixel of
  // x = 20 (fov 40 on 19 rows: a pixel is 2 tan 20 deg * 100 / 19 = 3.83 m at 100 m).
  const int sx =
      cx + int(std::lround(20.0 / (2.0 * std::tan(20.0 * 3.14159265358979 / 180.0) * 88.0 / 19.0)));
  EXPECT_EQ(at(sx, cy, "objectId"), 0.0f);
  EXPECT_EQ(at(sx, cy, "materialId"), 0.0f);
  EXPECT_NEAR(at(sx, cy, "albedo.R"), 0.8f, 1e-6f);
  EXPECT_LT(at(sx, cy, "Z"), 100.0f);
  EXPECT_TRUE(fs::exists(dir_.file("aov.steps.png")));
  // AOVs need an EXR; an unknown AOV is named.
  expectInputError("render " + scene + " -o " + dir_.file("aov.png") + " --aov z",
                   "must end in .exr");
  expectInputError("render " + scene + " -o " + out + " --aov z,q",
                   "--aov z,q: render.aovs: unknown AOV 'q'");
}

// The samples AOV: under edge-adaptive antialiasing, flat ground keeps its one sample,
// the sphere's silhouette takes all four, and the channel's mean is the stats' mean.
TEST_F(Cli, TheSamplesAovShowsWhereEachPixelWasSampled) {
  const std::string scene = dir_.file("samples.json");
  std::ofstream(scene) << R"({
    "camera": {"position": [0, 100, 0], "yaw": 0, "pitch": -90, "fov": 40},
    "terrain": {"albedo": [0.3, 0.4, 0.5], "size": [4000, 4000]},
    "sun": {"shadows": false}, "sky": {"type": "gradient"},
    "objects": [{"type": "sphere", "radius": 12, "position": [0, 6, 0]}],
    "render": {"width": 64, "height": 36, "spp": 4, "ao": false}})";
  const std::string out = dir_.file("samples.exr"), stats = dir_.file("samples.stats.json");
  CliRun r = runCli("render " + scene + " -o " + out + " -q --aov samples --stats " + stats);
  ASSERT_EQ(r.status, 0) << r.err;
  const ExrChannels exr = readExrChannels(out);
  ASSERT_EQ(exr.spec.nchannels, 4);
  double sum = 0.0;
  float least = 1e9f, most = 0.0f;
  for (int y = 0; y < exr.spec.height; ++y)
    for (int x = 0; x < exr.spec.width; ++x) {
      const float n = exr.at(x, y, "samples");
      sum += n;
      least = std::min(least, n);
      most = std::max(most, n);
    }
  EXPECT_EQ(exr.at(1, 1, "samples"), 1.0f);  // plain ground in a corner
  EXPECT_EQ(least, 1.0f);
  EXPECT_EQ(most, 4.0f);
  const nlohmann::json js = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_NEAR(sum / (exr.spec.width * exr.spec.height),
              js.at("samples_per_pixel_mean").get<double>(), 1e-9);
}

TEST_F(Cli, AStatsPathThatCannotBeWrittenLeavesTheImageAlone) {
  const std::string out = dir_.file("out.png");
  ASSERT_EQ(runCli("render " + scene_ + " -o " + out + " -q").status, 0);
  const auto mtime = fs::last_write_time(out);
  CliRun r = runCli("render " + scene_ + " -o " + out + " --stats " + dir_.path().string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(fs::last_write_time(out), mtime) << "the PNG was replaced before the stats failed";
}

// terramarch convert: a DEM (an ESRI ASCII grid, 30 m cells, heights 10 ... 44 m) to a
// 16-bit PNG and to float metres; the printed keys place each output where the input
// was, to within 16 bits of its height range or exactly; bad outputs are refused.
TEST_F(Cli, ConvertWritesAHeightmapAndTheKeysThatPlaceIt) {
  const std::string grid = dir_.file("grid.asc");
  std::ofstream(grid) << "ncols 5\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 30\n"
                         "10 11 12 13 14\n20 21 22 23 24\n30 31 32 33 34\n40 41 42 43 44\n";
  const Heightfield source = loadHeightfield(grid);
  for (const std::string ext : {"png", "r32"}) {
    const std::string out = dir_.file("out." + ext);
    CliRun r = runCli("convert " + grid + " -o " + out + " -q");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json keys = nlohmann::json::parse(r.out);
    const nlohmann::json& t = keys.at("terrain");
    EXPECT_EQ(t.at("size"), nlohmann::json({120.0, 90.0})) << r.out;
    // The keys, read as a scene, give back the DEM's heights.
    Scene scene = parseScene(keys.dump(), "keys.json", dir_.path().string());
    const Heightfield back = loadHeightfield(scene.terrain.heightmap, scene.terrain.raw);
    const TerrainFrame frame = TerrainFrame::from(scene.terrain, back);
    ASSERT_EQ(back.values.size(), source.values.size());
    // Half a 16-bit step of the 34 m range, and float32's rounding of the samples.
    const double tolerance = ext == "png" ? 0.5 * 34.0 / 65535.0 + 1e-5 : 1e-5;
    for (size_t i = 0; i < source.values.size(); ++i)
      EXPECT_NEAR(frame.worldHeight(back.values[i]), source.values[i], tolerance)
          << ext << " " << i;
    EXPECT_NEAR(frame.cellMetres.x, 30.0, 1e-9);
  }
  // --crop keeps the spacing and moves the centre; --heights maps the crop's 21 ... 43 m
  // onto 100 ... 200 m.
  {
    CliRun r = runCli("convert " + grid + " -o " + dir_.file("crop.exr") +
                      " --crop 1,1,3,3 --heights 100,200 -q");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json keys = nlohmann::json::parse(r.out);
    EXPECT_EQ(keys["terrain"]["size"], nlohmann::json({60.0, 60.0})) << r.out;
    const glm::dvec2 was = TerrainFrame::from(TerrainDesc{}, source).minCorner;
    EXPECT_NEAR(double(keys["terrain"]["centre"][0]), was.x + 30.0 + 30.0, 1e-9) << r.out;
    EXPECT_NEAR(double(keys["terrain"]["centre"][1]), was.y + 30.0 + 30.0, 1e-9) << r.out;
    const Heightfield back = loadHeightfield(dir_.file("crop.exr"));
    ASSERT_EQ(back.width, 3);
    ASSERT_EQ(back.height, 3);
    float lo = 1e30f, hi = -1e30f;
    for (int z = 1; z <= 3; ++z)
      for (int x = 1; x <= 3; ++x)
        lo = std::min(lo, source.at(x, z)), hi = std::max(hi, source.at(x, z));
    for (int z = 0; z < 3; ++z)
      for (int x = 0; x < 3; ++x)
        EXPECT_NEAR(back.at(x, z), 100.0 + (source.at(x + 1, z + 1) - lo) * 100.0 / (hi - lo),
                    1e-4);
  }
  // --resize resamples the bilinear surface over the same extent: corners kept, and the
  // middle of 3 samples across 5 is the old middle.
  {
    CliRun r = runCli("convert " + grid + " -o " + dir_.file("small.r32") + " --resize 3,2 -q");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json keys = nlohmann::json::parse(r.out);
    EXPECT_EQ(keys["terrain"]["size"], nlohmann::json({120.0, 90.0})) << r.out;
    EXPECT_EQ(keys["terrain"]["raw_size"], nlohmann::json({3, 2})) << r.out;
    Scene scene = parseScene(keys.dump(), "keys.json", dir_.path().string());
    const Heightfield back = loadHeightfield(scene.terrain.heightmap, scene.terrain.raw);
    EXPECT_NEAR(back.at(0, 0), source.at(0, 0), 1e-5);
    EXPECT_NEAR(back.at(2, 1), source.at(4, 3), 1e-5);
    EXPECT_NEAR(back.at(1, 0), source.at(2, 0), 1e-5);
  }
  auto refused = [&](const std::string& args, const std::string& needle,
                     const std::string& output) {
    CliRun r = runCli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (!output.empty()) EXPECT_FALSE(fs::exists(output)) << args;
  };
  refused("convert " + grid + " -o " + dir_.file("out.jpg"), "unknown heightmap format 'jpg'",
          dir_.file("out.jpg"));
  refused("convert " + grid, "missing -o", "");
  refused("convert " + grid + " -o " + dir_.file("c.png") + " --crop 3,0,4,4",
          "--crop 3,0,4,4: expected X,Z,W,H", dir_.file("c.png"));
  refused("convert " + grid + " -o " + dir_.file("c.png") + " --crop 0,0,two,2",
          "'two' is not a number", dir_.file("c.png"));
  refused("convert " + grid + " -o " + dir_.file("c.png") + " --resize 1,5", "--resize 1,5",
          dir_.file("c.png"));
  refused("convert " + grid + " -o " + dir_.file("c.png") + " --heights 5,5", "--heights 5,5",
          dir_.file("c.png"));
  refused("convert " + dir_.file("none.asc") + " -o " + dir_.file("x.png"), "none.asc",
          dir_.file("x.png"));
}

// The shipped heightmaps are what the README's commands make (tools/terragen.cpp, one
// thread, so any machine gives the same samples): a change to the generator that moves
// them shows here, and the maps are regenerated with it.
TEST(Terragen, TheShippedMapsAreWhatTheirCommandsMake) {
  const test::TempDir dir;
  struct Shipped {
    const char *file, *style;
    int seed;
  };
  for (const Shipped m :
       {Shipped{"alpine_1025.png", "alpine", 7}, Shipped{"hills_1025.png", "hills", 3},
        Shipped{"range_1025.png", "eroded", 7}}) {
    const std::string out = dir.file(m.file);
    const std::string cmd = std::string(TERRAMARCH_TERRAGEN) + " -o " + out +
                            " --size 1025 --style " + m.style + " --seed " +
                            std::to_string(m.seed) + " >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Image made = readImage(out);
    const Image shipped = readImage(test::sourcePath(std::string("textures/") + m.file));
    EXPECT_EQ(made.pixels, shipped.pixels) << m.file << " differs from `" << cmd << "`";
  }
  // And a bad style is refused with the usage, exit 2, writing nothing.
  const std::string bad = dir.file("bad.png");
  const std::string cmd =
      std::string(TERRAMARCH_TERRAGEN) + " -o " + bad + " --style rivers 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  EXPECT_FALSE(std::ifstream(bad).good());
}
