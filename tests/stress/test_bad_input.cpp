// The bad-input catalogue: every way a user can hand terramarch something broken, as a
// table. Each case must exit 2 with one line on stderr that names the file, key, option
// or value at fault, and must leave the folder it works in exactly as it was: no output
// written (a fresh path stays absent, an existing output keeps its bytes) and no input
// touched. Classes: devices, pipes, folders and symlink loops where files belong;
// truncated and corrupt PNG, EXR and JPEG as heightmaps, colour maps, material
// textures and sky faces; NaN and infinity in every kind of image; JSON that is
// malformed, of the wrong types or overflowing; values out of their documented ranges;
// outputs that cannot be written; options that do not apply.
// TERRAMARCH_SHOW_MESSAGES=1 prints every message, to read them all at once.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <map>

#include "cli_util.h"
#include "core/image_io.h"
#include "terrain/heightfield.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

// Every entry under root: a regular file by its bytes, anything else by its type, so
// that a change to any of them, or a new one, shows.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> entries;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path& p = it->path();
    const fs::file_status st = it->symlink_status();
    if (fs::is_symlink(st)) {
      entries[p.string()] = "link to " + fs::read_symlink(p).string();
    } else if (fs::is_regular_file(st)) {
      std::ifstream in(p, std::ios::binary);
      entries[p.string()] = std::string(std::istreambuf_iterator<char>(in), {});
    } else {
      entries[p.string()] = fs::is_directory(st) ? "folder" : "special";
    }
  }
  return entries;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(BadInput, EveryCaseExitsTwoNamesTheCulpritAndChangesNothing) {
  test::TempDir dir;
  const auto at = [&](const std::string& name) { return dir.file(name); };
  // A good scene on a small map, and good images to break.
  test::writeHeightfieldPng16(at("map.png"), test::randomHeightfield(33, 33, 3, 3));
  writeBytes(at("s.json"),
             R"({"terrain": {"heightmap": "map.png", "size": [400, 400], "height_range": [0, 60]},
      "camera": {"position": [0, 120, 300], "look_at": [0, 20, 0]},
      "render": {"width": 16, "height": 9, "spp": 1}})");
  const std::string s = at("s.json");
  writeExr(at("good.exr"), makeImage(16, 16, 1, 0.5f), ImageMetadata{});
  writePng8(at("good.png"), makeImage(16, 16, 3, 0.5f));
  std::system(("oiiotool " + at("good.png") + " -o " + at("good.jpg") + " 2>/dev/null").c_str());
  const bool haveJpeg = fs::exists(at("good.jpg"));
  const std::string png = readBytes(at("map.png")), exr = readBytes(at("good.exr"));
  writeBytes(at("trunc.png"), png.substr(0, png.size() / 2));
  writeBytes(at("corrupt.png"), "\x89PNG\r\n\x1a\nnot really a png");
  writeBytes(at("empty.png"), "");
  writeBytes(at("trunc.exr"), exr.substr(0, 200));
  writeBytes(at("corrupt.exr"), "v/1\x01 not really an exr");
  // A header whose attribute declares 2 GB: OpenEXR 3.1 allocated it before refusing.
  writeBytes(at("bomb.exr"),
             std::string("v/1\x01\x02\0\0\0comment\0string\0\xff\xff\xff\x7f", 28) + "abc");
  if (haveJpeg) {
    const std::string jpg = readBytes(at("good.jpg"));
    writeBytes(at("trunc.jpg"), jpg.substr(0, jpg.size() / 3));
  }
  writeBytes(at("corrupt.jpg"), "\xff\xd8\xff\xe0 not really a jpeg");
  {
    Image nan = makeImage(16, 16, 1, 0.5f), nan3 = makeImage(16, 16, 3, 0.5f);
    nan.at(4, 7, 0) = std::nanf("");
    nan3.at(2, 9, 1) = std::nanf("");
    writeExr(at("nan.exr"), nan, ImageMetadata{});
    writeExr(at("nan3.exr"), nan3, ImageMetadata{});
    std::vector<float> raw(17 * 17, 0.25f);
    raw[40] = INFINITY;
    writeBytes(at("inf.r32"),
               std::string(reinterpret_cast<const char*>(raw.data()), raw.size() * 4));
    writeBytes(at("odd.r16"), std::string(17 * 17 * 2 + 1, '\0'));
    // Skies: a face with a NaN, a folder without its last face, a truncated face, and a
    // single image with an infinity.
    for (const char* sky : {"sky_nan", "sky_missing", "sky_trunc"}) fs::create_directories(at(sky));
    for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
      Image img = makeImage(8, 8, 3, 0.5f);
      const std::string f = std::string(face) + ".exr";
      writeExr(at("sky_trunc/" + f), img, ImageMetadata{});
      if (f != "nz.exr") writeExr(at("sky_missing/" + f), img, ImageMetadata{});
      if (f == "py.exr") img.at(3, 5, 1) = std::nanf("");
      writeExr(at("sky_nan/" + f), img, ImageMetadata{});
    }
    writeBytes(at("sky_trunc/pz.exr"), readBytes(at("sky_trunc/pz.exr")).substr(0, 120));
    Image latlong = makeImage(32, 16, 3, 0.5f);
    latlong.at(20, 3, 2) = INFINITY;
    writeExr(at("sky_inf.exr"), latlong, ImageMetadata{});
  }
  // Files where folders belong and folders where files belong, devices, pipes, loops.
  fs::create_directories(at("folder.json"));
  fs::create_directories(at("dir.png"));
  fs::create_directories(at("outdir.png"));
  ASSERT_EQ(::mkfifo(at("fifo.png").c_str(), 0600), 0) << std::strerror(errno);
  fs::create_symlink(at("loop_b"), at("loop_a"));
  fs::create_symlink(at("loop_a"), at("loop_b"));
  // Scene files that are not scenes.
  writeBytes(at("overflow.json"), R"({"render": {"exposure": 1e309}})");
  writeBytes(at("bad.json"), "{\"render\": {");
  writeBytes(at("trailing.json"), R"({"render": {"width": 16}} x)");
  writeBytes(at("empty.json"), "");
  writeBytes(at("binary.json"), std::string("\x00\x01\xfe\xff\x80 binary", 12));
  writeBytes(at("wrongtype.json"), R"({"render": [16, 9]})");
  writeBytes(at("typo.json"), R"({"rendr": {"width": 16}})");
  writeBytes(at("wide_crowns.json"),
             R"({"terrain": {"scatter": [{"spacing": 5, "height": 20, "crown_width": 8}]}})");
  writeBytes(at("many_layers.json"), R"({"terrain": {"scatter": [{}, {}, {}]}})");
  writeBytes(at("bad_band.json"), R"({"terrain": {"scatter": [{"altitude": [300, 100]}]}})");
  writeBytes(at("deep.json"),
             "{\"x\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  writeBytes(at("shots_dupe.json"), R"({"scene": "s.json", "output": "o/{shot}.png",
      "shots": [{"name": "a"}, {"name": "a"}]})");
  writeBytes(at("shots_missing.json"),
             R"({"output": "o/{shot}.png", "shots": [{"name": "a", "scene": "gone.json"}]})");
  writeBytes(at("keep.png"), "an existing output that must keep these bytes");

  struct Case {
    std::string args, needle;
    bool appendOutput = true;  // add -o OUT (a fresh path, or keep.png, by turns)
  };
  const std::string set = "render " + s + " --set ";
  std::vector<Case> cases = {
      // Devices, pipes, folders and loops where files belong.
      {"render /dev/zero", "/dev/zero: is not a regular file"},
      {set + "terrain.heightmap=/dev/urandom", "/dev/urandom: is not a regular file"},
      {set + "sky.cubemap=/dev/zero", "/dev/zero: is not a regular file"},
      {set + "terrain.heightmap=" + at("fifo.png"), "fifo.png: is not a regular file"},
      {set + "terrain.heightmap=" + at("dir.png"), "dir.png: is a folder, expected an image file"},
      {set + "terrain.colour_map=" + at("dir.png"), "dir.png: is a folder"},
      {"render " + at("folder.json"), "folder.json: is a folder, expected a scene file"},
      {"render " + at("loop_a"), "loop_a: too many levels of symbolic links"},
      {set + "terrain.heightmap=" + at("loop_a"), "loop_a: too many levels of symbolic links"},
      {"render " + at("nope.json"), "nope.json: no such scene file"},
      {set + "terrain.heightmap=" + at("gone.png"), "gone.png: no such file"},
      {set + "terrain.colour_map=" + at("gone.png"), "gone.png: no such file"},
      {set + "terrain.colour_map=/dev/zero", "/dev/zero: is not a regular file"},
      // Truncated and corrupt images of each format, in each role.
      {set + "terrain.heightmap=" + at("trunc.png"), "trunc.png: corrupt image"},
      {set + "terrain.heightmap=" + at("corrupt.png"), "corrupt.png:"},
      {set + "terrain.heightmap=" + at("empty.png"), "empty.png:"},
      {set + "terrain.heightmap=" + at("trunc.exr"), "trunc.exr: corrupt EXR header"},
      {set + "terrain.heightmap=" + at("corrupt.exr"), "corrupt.exr: corrupt EXR header"},
      {set + "sky.cubemap=" + at("bomb.exr"),
       "bomb.exr: corrupt EXR header: attribute 'comment' declares 2147483647 bytes"},
      {set + "terrain.heightmap=" + at("corrupt.jpg"), "corrupt.jpg: cannot read image"},
      {set + "terrain.heightmap=" + at("odd.r16"), "odd.r16"},
      {set + "terrain.colour_map=" + at("trunc.png"), "trunc.png: corrupt image"},
      {set + "terrain.colour_map=" + at("corrupt.exr"), "corrupt.exr: corrupt EXR header"},
      {set + "terrain.colour_map=" + at("overflow.json"), "overflow.json: cannot read image"},
      {set + "terrain.rock_texture=" + at("trunc.png"), "trunc.png: corrupt image"},
      {set + "terrain.grass_texture=" + at("corrupt.jpg"), "corrupt.jpg: cannot read image"},
      {set + "sky.cubemap=" + at("trunc.exr"), "trunc.exr: corrupt EXR header"},
      {set + "sky.cubemap=" + at("sky_trunc"), "pz.exr: corrupt EXR header"},
      {set + "sky.cubemap=" + at("sky_missing"), "sky_missing: sky folder has no nz"},
      // NaN and infinity in every kind of image.
      {set + "terrain.heightmap=" + at("nan.exr"), "nan.exr"},
      {set + "terrain.heightmap=" + at("inf.r32"), "inf.r32"},
      {set + "terrain.colour_map=" + at("nan3.exr"), "nan3.exr"},
      {set + "terrain.snow_texture=" + at("nan3.exr"), "nan3.exr"},
      {set + "sky.cubemap=" + at("sky_nan"),
       "py.exr: sky texel 3,5 channel 1 is not a finite number"},
      {set + "sky.cubemap=" + at("sky_inf.exr"),
       "sky_inf.exr: sky texel 20,3 channel 2 is not a finite number"},
      // Scene files that are not scenes, or of the wrong shape.
      {"render " + at("bad.json"), "bad.json: malformed JSON"},
      {"render " + at("trailing.json"), "trailing.json: malformed JSON"},
      {"render " + at("empty.json"), "empty.json: malformed JSON"},
      {"render " + at("binary.json"), "binary.json: malformed JSON"},
      {"render " + at("overflow.json"), "overflow.json: malformed JSON: number overflow"},
      {"render " + at("wrongtype.json"), "wrongtype.json: render: expected object, got array"},
      {"render " + at("typo.json"), "typo.json: rendr: unknown key"},
      {"render " + at("wide_crowns.json"),
       "wide_crowns.json: terrain.scatter[0].crown_width: a crown of 10.4"},
      {"render " + at("many_layers.json"),
       "many_layers.json: terrain.scatter: at most 2 layers, got 3"},
      {"render " + at("bad_band.json"),
       "bad_band.json: terrain.scatter[0].altitude: expected [low, high] with low <= high"},
      {"render " + at("deep.json"), "deep.json: x: unknown key"},
      // Wrong JSON types and shapes through --set.
      {set + "render.width='\"abc\"'",
       "--set render.width: render.width: expected integer, got string"},
      {set + "render.width=1.5", "render.width: expected integer, got 1.5"},
      {set + "render.spp=null", "render.spp: expected integer, got null"},
      {set + "camera.position=[1,2]", "camera.position: expected array of 3 numbers, got 2"},
      {set + "camera.position=3", "camera.position: expected array of 3 numbers, got number"},
      {set + "objects={}", "objects: expected array of objects, got object"},
      {set + "terrain=[]", "terrain: expected object, got array"},
      {set + "sun.shadows='\"yes\"'", "sun.shadows: expected boolean, got string"},
      {set + "terrain.heightmap=3", "terrain.heightmap: expected string, got number"},
      {set + "'lights=[{\"type\":\"area\"}]'",
       "--set lights: lights[0].type: unknown value 'area'"},
      {set + "'objects=[{\"material\":\"nope\"}]'",
       "--set objects: objects[0].material: no material named 'nope'"},
      {set + "render", "--set render: expected key.path=value"},
      {set + "=1", "--set =1: expected key.path=value"},
      {set + "render.colour=1", "--set render.colour: render.colour: unknown key"},
      {set + "objects[0].radius=1", "--set objects[0].radius=1: 'objects' has no element 0"},
      // Overflowing numbers and values out of their documented ranges.
      {set + "render.exposure=1e309", "--set render.exposure=1e309: number out of range"},
      {set + "camera.position=[0,-1e309,0]", "camera.position=[0,-1e309,0]: number out of range"},
      {set + "camera.position=[0,1e308,0]",
       "camera.position: element 1: value 1e+308 is out of range"},
      {set + "sky.zenith=[1e308,0,0]",
       "sky.zenith: element 0: value 1e+308 is out of range [0, 1e+06]"},
      {set + "fog.colour=[0,1e308,0]", "fog.colour: element 1"},
      {set + "sun.colour=[0,0,1e308]", "sun.colour: element 2"},
      {set + "terrain.height_range=[0,1e308]", "terrain.height_range"},
      {set + "terrain.size=[1e308,1e308]", "terrain.size"},
      {set + "camera.fov=180", "camera.fov: value 180 is out of range [1, 170]"},
      {set + "render.height=1e20", "render.height: value 1e+20 is out of range [1, 16384]"},
      {set + "fog.density=-1", "fog.density: value -1 is out of range [0, 1]"},
      {set + "sun.direction=[0,0,0]", "sun.direction: direction must not be zero"},
      {set + "camera.look_at=[0,120,300]", "camera.look_at: must differ from camera.position"},
      {set + "terrain.colour_map_weight=2",
       "terrain.colour_map_weight: value 2 is out of range [0, 1]"},
      {set + "sun.shadow_method=soft",
       "sun.shadow_method: unknown value 'soft', expected one of: map, ray"},
      {set + "terrain.scatter_distance=-5", "terrain.scatter_distance: value -5 is out of range"},
      {set + "terrain.edge=wrap",
       "terrain.edge: unknown value 'wrap', expected one of: void, skirt, clamp"},
      {set + "terrain.water_level=1e300", "terrain.water_level: value 1e+300 is out of range"},
      {set + "terrain.water_absorption=[-1,0,0]",
       "terrain.water_absorption: element 0: value -1 is out of range"},
      {set + "terrain.water_colour=[0,2,0]", "terrain.water_colour: element 1"},
      {set + "terrain.water_waves=-1", "terrain.water_waves"},
      {set + "atmosphere.density=1e9", "atmosphere.density"},
      {set + "atmosphere.aerial_perspective=3", "atmosphere.aerial_perspective"},
      {set + "sun.through_atmosphere=yes", "sun.through_atmosphere"},
      {set + "render.tonemap=filmic",
       "render.tonemap: unknown value 'filmic', expected one of: aces, linear, agx"},
      {set + "render.auto_exposure=1", "render.auto_exposure"},
      // Options: blamed on the option, not on the key it stands for.
      {"render " + s + " --spp 0", "--spp: render.spp: value 0 is out of range [1, 4096]"},
      {"render " + s + " --width 0", "--width: render.width: value 0 is out of range"},
      {"render " + s + " --width abc", "--width: render.width: expected integer, got string"},
      {"render " + s + " --width 1e309", "--width 1e309: number out of range"},
      {"render " + s + " --method bogus", "--method: render.method: unknown value 'bogus'"},
      {"render " + s + " --steps -1", "--steps: render.steps: value -1 is out of range"},
      {"render " + s + " --backend vulkan", "unknown backend"},
      {"render " + s + " --fast", "--fast: unknown option"},
      {"render " + s + " --shard 1/2", "--shard: shards a shot list: give --shots too"},
      {"render " + s + " --list", "--list: lists a shot list: give --shots too"},
      {"render " + s + " " + s, "render: expected one scene file"},
      {"render " + s, "render: missing -o OUT.png|OUT.exr", false},
      {"render " + s + " -o", "-o: option needs a value", false},
      // Outputs that cannot be written: checked before anything renders.
      {"render " + s + " -o " + at("x.jpg"), "x.jpg: output must end in .png or .exr", false},
      {"render " + s + " -o " + at("outdir.png"), "outdir.png: output path is a folder", false},
      {"render " + s + " -o " + at("fifo.png"), "fifo.png: output path is not a regular file",
       false},
      {"render " + s + " -o " + at("no/such/folder/x.png"), "output folder", false},
      {"render " + s + " --stats " + dir.path().string(), "output path is a folder"},
      {"render " + s + " --stats " + at("no/such/folder/s.json"), "output folder"},
      {"render " + s + " --stats " + at("fifo.png"), "fifo.png: output path is not a regular file"},
      {"render " + s + " --aov z", "--aov z: render.aovs: AOVs are EXR channels"},
      {"render " + s + " --aov z,q", "--aov z,q: render.aovs: unknown AOV 'q'"},
      // The other commands, and shot lists.
      {"paint", "paint: unknown command", false},
      {"render --shots /dev/zero",
       "/dev/zero: is not a regular file (a device, pipe or socket), expected a shot list", false},
      {"render --shots " + at("gone.json"), "gone.json: no such shot list", false},
      {"render --shots " + at("shots_dupe.json"), "shots[1].name: 'a' is also shots[0]'s name",
       false},
      {"render --shots " + at("shots_missing.json"), "gone.json: no such scene file", false},
      {"render --shots " + s, "s.json: output: missing", false},
      {"accuracy " + s, "accuracy: missing --json OUT.json", false},
      {"accuracy " + s + " --json " + dir.path().string(), "output path is a folder", false},
      {"accuracy " + at("typo.json") + " --json " + at("a.json"), "typo.json: rendr: unknown key",
       false},
      {"convert " + s + " -o " + at("out.jpg"), "out.jpg: unknown heightmap format 'jpg'", false},
      {"convert " + at("trunc.png") + " -o " + at("out.png"), "trunc.png: corrupt image", false},
      {"convert /dev/zero -o " + at("out.png"), "/dev/zero: is not a regular file", false},
      {"bake " + at("gone.png"), "gone.png: no such file", false},
      {"sky " + s + " -o " + at("sky_out") + " --format tiff", "--format tiff: expected exr or png",
       false},
      {"sky " + s + " -o " + at("c.tif") + " --layout cross",
       "a cross is one image: the output must end in .exr or .png", false},
      {"sky " + s + " -o " + at("sky_out") + " --layout hex",
       "--layout hex: expected faces, cross, strip or equirect", false},
      {"sky " + at("sky_missing") + " -o " + at("c.exr") + " --layout strip",
       "sky_missing: sky folder has no nz", false},
      {"convert " + s + " -o " + at("c.png") + " --crop 0,0,1,1",
       "--crop 0,0,1,1: expected X,Z,W,H", false},
      {"convert " + s + " -o " + at("c.png") + " --resize 9,1e9", "--resize 9,1e9: expected W,H",
       false},
  };
  if (haveJpeg)
    cases.push_back({set + "terrain.heightmap=" + at("trunc.jpg"), "trunc.jpg: cannot read image"});
  EXPECT_GE(cases.size(), 60u);

  const auto before = snapshot(dir.path());
  int index = 0;
  for (const Case& c : cases) {
    std::string args = c.args;
    if (c.appendOutput) args += " -o " + (index++ % 2 ? at("keep.png") : at("fresh.png"));
    const test::CliRun r = test::runCli(args, "TERRAMARCH_CACHE_DIR=" + at("cache"));
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(test::lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos)
        << args << "\n  expected '" << c.needle << "' in: " << r.err;
    EXPECT_LT(r.err.size(), 600u) << args << ": an overlong message";
    if (std::getenv("TERRAMARCH_SHOW_MESSAGES")) std::printf("%s", r.err.c_str());
    const auto after = snapshot(dir.path());
    for (const auto& [path, content] : after) {
      if (path.rfind(at("cache"), 0) == 0) continue;  // a cache may be written
      auto it = before.find(path);
      EXPECT_TRUE(it != before.end()) << args << " wrote " << path;
      if (it != before.end()) EXPECT_TRUE(it->second == content) << args << " changed " << path;
    }
    for (const auto& [path, content] : before)
      EXPECT_TRUE(after.count(path)) << args << " removed " << path;
  }
  std::printf("%zu bad inputs refused by name, nothing written\n", cases.size());

  // A path of 100k characters is named, shortened: the message stays one short line.
  const std::string longPath = "/" + std::string(100000, 'x') + ".json";
  const test::CliRun r = test::runCli("render " + longPath + " -o " + at("fresh.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(test::lineCount(r.err), 1);
  EXPECT_LT(r.err.size(), 2000u) << "the path was echoed whole";
  EXPECT_NE(r.err.find("scene file"), std::string::npos) << r.err.substr(r.err.size() - 200);
  EXPECT_FALSE(fs::exists(at("fresh.png")));
}
