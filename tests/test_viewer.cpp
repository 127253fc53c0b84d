// The explorer in a real window under Xvfb, driven by a script: it walks north, takes
// a shot, survives a broken sky, swaps the sky without recompiling, saves the shot as a
// scene, and that scene renders headless to the same image; its moving frames,
// reprojected, look like traced ones; bad arguments fail before any window, in one line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/image_io.h"
#include "scene/scene.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

int run(const std::string& cmd) {
  int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128;
}

double meanAbsDiff(const Image& a, const Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
  return sum / double(a.pixels.size());
}

}  // namespace

TEST(Viewer, ScriptedWalkSwapAndSavedShot) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  test::TempDir dir;
  const std::string cmd = "cd " + dir.path().string() +
                          " && xvfb-run -a -s '-screen 0 1024x768x24' " + TERRAMARCH_VIEWER + " " +
                          test::sourcePath("tests/scenes/viewer_walk.json") + " --script " +
                          test::sourcePath("tests/scripts/walk_and_swap.txt") +
                          // A target no frame meets: moving frames drop to a reduced size, and the
                          // still frames after them must start a new accumulation at full size.
                          " --frames 60 --width 320 --height 180 --target-fps 500 --stats "
                          "stats.json --screenshot after.png"
                          " > out.txt 2> err.txt";
  ASSERT_EQ(run(cmd), 0) << std::ifstream(dir.file("err.txt")).rdbuf();
  nlohmann::json st = nlohmann::json::parse(std::ifstream(dir.file("stats.json")));
  // Walked north (-z) for one second at 40 m/s, in walk mode, at eye height.
  EXPECT_NEAR(double(st["camera_position"][2]), 600.0 - 40.0, 2.0);
  EXPECT_NEAR(double(st["camera_position"][0]), 0.0, 1e-6);
  EXPECT_EQ(st["mode"], "walk");
  EXPECT_NEAR(double(st["camera_position"][1]) - double(st["ground_height"]), 1.8, 0.1);
  // The broken sky was reported and skipped; the good one loaded; nothing recompiled.
  std::stringstream err;
  err << std::ifstream(dir.file("err.txt")).rdbuf();
  EXPECT_NE(err.str().find("no_such_sky_folder: no such sky file or folder"), std::string::npos)
      << err.str();
  EXPECT_NE(std::string(st["sky"]).find("textures/skies/sunset"), std::string::npos);
  EXPECT_EQ(int(st["program_compiles_after_start"]), 0);
  EXPECT_GT(int(st["samples"]), 4);  // refined progressively once still, a few tiles a frame
  // The frame-time distributions, moving and still, and the least resolution scale used.
  for (const char* k : {"moving_frame_ms", "still_frame_ms"})
    for (const char* q : {"median", "p95", "max"}) EXPECT_GE(double(st[k][q]), 0.0) << k << q;
  EXPECT_TRUE(st["still_frame_ms"].contains("frames"));  // after the first second only
  // The first frame compiles the program (the driver's JIT): it is reported apart.
  EXPECT_GE(int(st["warm_up_frame_ms"]["frames"]), 1);
  EXPECT_LE(double(st["resolution_scale_min"]), 1.0);
  EXPECT_TRUE(bool(st["reproject"]));
  EXPECT_LE(double(st["resolution_scale_moving"]["median"]), 1.0);

  Image before = readImage(dir.file("before_swap.png")), after = readImage(dir.file("after.png"));
  ASSERT_EQ(before.pixels.size(), after.pixels.size());
  EXPECT_GT(meanAbsDiff(before, after), 0.01) << "the sky swap should change the image";

  // The saved shot renders headless to the same image, at the samples the viewer had
  // reached by its last frame (the shot holds those it had when saved, one or two
  // depending on how many tiles the frames before found time for).
  ASSERT_TRUE(fs::exists(dir.file("saved_shot.json")));
  ASSERT_EQ(run(std::string(TERRAMARCH_BINARY) + " render " + dir.file("saved_shot.json") + " -o " +
                dir.file("headless.png") + " -q --spp " + std::to_string(int(st["samples"]))),
            0);
  Image headless = readImage(dir.file("headless.png"));
  ASSERT_EQ(headless.pixels.size(), after.pixels.size());
  EXPECT_LT(meanAbsDiff(headless, after), 1.0 / 255.0);
}

TEST(Viewer, BadInputExitsTwoBeforeOpeningAWindow) {
  test::TempDir dir;
  EXPECT_EQ(run(std::string(TERRAMARCH_VIEWER) + " " + dir.file("missing.json") + " 2> " +
                dir.file("err.txt")),
            2);
  std::stringstream err;
  err << std::ifstream(dir.file("err.txt")).rdbuf();
  EXPECT_NE(err.str().find("missing.json: no such scene file"), std::string::npos) << err.str();
  std::ofstream(dir.file("bad.txt")) << "0.5\n";
  EXPECT_EQ(
      run(std::string(TERRAMARCH_VIEWER) + " " + test::sourcePath("tests/scenes/viewer_walk.json") +
          " --script " + dir.file("bad.txt") + " 2>/dev/null"),
      2);
  EXPECT_EQ(run(std::string(TERRAMARCH_VIEWER) + " --bogus 2>/dev/null"), 2);
}

TEST(Viewer, RecordsAPathThatAShotListRenders) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  test::TempDir dir;
  const std::string cmd =
      "cd " + dir.path().string() + " && xvfb-run -a -s '-screen 0 640x480x24' " +
      TERRAMARCH_VIEWER + " " + test::sourcePath("tests/scenes/viewer_walk.json") + " --script " +
      test::sourcePath("tests/scripts/record_path.txt") +
      " --frames 75 --width 96 --height 54 --stats stats.json > out.txt 2> err.txt";
  ASSERT_EQ(run(cmd), 0) << std::ifstream(dir.file("err.txt")).rdbuf();
  nlohmann::json st = nlohmann::json::parse(std::ifstream(dir.file("stats.json")));
  ASSERT_EQ(st["recorded_paths"].size(), 1u) << st.dump();
  EXPECT_FALSE(bool(st["recording"]));
  const std::string saved = dir.file(std::string(st["recorded_paths"][0]));
  // Recorded from 0.1 s to 1.6 s of script time: a key every quarter second, the first
  // where the camera stood, increasing in time, the look-at turning with the mouse.
  const Scene s = loadScene(saved);
  ASSERT_GE(s.camera.path.size(), 6u);
  EXPECT_LE(s.camera.path.size(), 8u);
  EXPECT_NEAR(s.camera.path.front().position.z, 600.0, 1e-6);
  for (size_t i = 1; i < s.camera.path.size(); ++i)
    EXPECT_GT(s.camera.path[i].timeSeconds, s.camera.path[i - 1].timeSeconds);
  EXPECT_NEAR(s.camera.path.back().timeSeconds, 1.5, 0.05);
  const CameraKey& first = s.camera.path.front();
  const CameraKey& last = s.camera.path.back();
  EXPECT_LT(last.position.z, first.position.z - 20.0) << "flew north while recording";
  EXPECT_GT(last.lookAt.x - last.position.x, first.lookAt.x - first.position.x + 1.0)
      << "the mouse turned the view east";
  // The flight after the recording stopped (east, on D) is not on the path.
  EXPECT_GT(double(st["camera_position"][0]), last.position.x + 5.0);
  // A shot list renders the recorded path as frames.
  std::ofstream(dir.file("shots.json"))
      << R"({"output": "frames/{frame:04d}.png", "set": ["render.width=32", "render.height=18", "render.spp=1"],
            "shots": [{"name": "rec", "scene": ")"
      << saved << R"(", "frames": 3, "seconds": [0, 1.5]}]})";
  ASSERT_EQ(run("cd " + dir.path().string() + " && " + TERRAMARCH_BINARY +
                " render --shots shots.json -q"),
            0);
  for (const char* f : {"frames/0000.png", "frames/0001.png", "frames/0002.png"})
    EXPECT_TRUE(fs::exists(dir.file(f))) << f;
}

// render.auto_exposure in the viewer: the exposure it settles on, looking at a still
// view, is the one the headless render of the same view adds (both measure the image's
// log-average luminance).
TEST(Viewer, AutoExposureSettlesWhereTheHeadlessRenderPutsIt) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  test::TempDir dir;
  std::ofstream(dir.file("dim.json"))
      << R"({"camera": {"position": [0, 300, 600], "yaw": 0, "pitch": 12, "fov": 60},
             "terrain": {"heightmap": ")"
      << test::sourcePath("textures/hills_1025.png")
      << R"(", "size": [4096, 4096], "height_range": [0, 420]},
             "sun": {"direction": [-0.72, 0.42, -0.25], "intensity": 0.3},
             "sky": {"intensity": 0.1},
             "render": {"width": 96, "height": 54, "spp": 8, "auto_exposure": true}})";
  ASSERT_EQ(
      run("cd " + dir.path().string() + " && xvfb-run -a -s '-screen 0 640x480x24' " +
          TERRAMARCH_VIEWER + " dim.json --frames 40 --width 96 --height 54 --stats view.json" +
          " > out.txt 2> err.txt"),
      0)
      << std::ifstream(dir.file("err.txt")).rdbuf();
  ASSERT_EQ(run("cd " + dir.path().string() + " && " + TERRAMARCH_BINARY +
                " render dim.json -o dim.png --stats cli.json -q"),
            0);
  const nlohmann::json view = nlohmann::json::parse(std::ifstream(dir.file("view.json")));
  const nlohmann::json cli = nlohmann::json::parse(std::ifstream(dir.file("cli.json")));
  const double viewerStops = double(view["auto_exposure_stops"]);
  const double cliStops = double(cli["auto_exposure_stops"]);
  EXPECT_GT(cliStops, 2.0) << "a dim scene is brightened";
  EXPECT_NEAR(viewerStops, cliStops, 0.2);
}

// Moving frames reprojected (a quarter of the pixels traced) show what tracing them all
// shows: the same walk, held at full resolution, screenshot while still walking.
TEST(Viewer, AReprojectedMovingFrameLooksLikeATracedOne) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  test::TempDir dir;
  for (const std::string mode : {"reprojected", "traced"}) {
    const std::string cmd =
        "cd " + dir.path().string() + " && xvfb-run -a -s '-screen 0 1024x768x24' " +
        TERRAMARCH_VIEWER + " " + test::sourcePath("tests/scenes/viewer_walk.json") + " --script " +
        test::sourcePath("tests/scripts/walk_on.txt") +
        " --frames 12 --width 320 --height 180 --target-fps 1 --screenshot " + mode + ".png" +
        (mode == "traced" ? " --no-reproject" : "") + " > out.txt 2> err.txt";
    ASSERT_EQ(run(cmd), 0) << std::ifstream(dir.file("err.txt")).rdbuf();
  }
  const Image reprojected = readImage(dir.file("reprojected.png")),
              traced = readImage(dir.file("traced.png"));
  ASSERT_EQ(reprojected.pixels.size(), traced.pixels.size());
  const double diff = meanAbsDiff(reprojected, traced);
  std::printf("mean |reprojected - traced| %.4f\n", diff);
  EXPECT_LT(diff, 0.02);
}

// Bad arguments fail before any window opens: exit 2, one line naming what was wrong.
TEST(Viewer, BadArgumentsGetOneLineThatNamesThem) {
  test::TempDir dir;
  struct Case {
    std::string args, expected;
  };
  for (const Case& c :
       {Case{"", "expected a scene file"},
        Case{dir.file("no_such_scene.json"), "no_such_scene.json: no such scene file"},
        Case{test::sourcePath("tests/scenes/viewer_walk.json") + " --width 17 --height 9",
             "--width 17 --height 9: the window must be at least 16x16"},
        Case{test::sourcePath("tests/scenes/viewer_walk.json") + " --width wide",
             "--width wide: expected a number"},
        Case{test::sourcePath("tests/scenes/viewer_walk.json") + " --fast",
             "--fast: unknown option"}}) {
    const std::string err = dir.file("err.txt");
    EXPECT_EQ(run(std::string(TERRAMARCH_VIEWER) + " " + c.args + " > /dev/null 2> " + err), 2)
        << c.args;
    std::ifstream in(err);
    std::string first, rest;
    std::getline(in, first);
    std::getline(in, rest, '\0');
    EXPECT_NE(first.find(c.expected), std::string::npos) << c.args << ": " << first;
    EXPECT_TRUE(rest.empty()) << c.args << ": more than one line: " << rest;
  }
}
