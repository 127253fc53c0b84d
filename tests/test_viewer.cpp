// The explorer in a real window under Xvfb, driven by a script: it walks north, takes
// a shot, survives a broken sky, swaps the sky without recompiling, saves the shot as a
// scene, and that scene renders headless to the same image.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/image_io.h"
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
  EXPECT_GT(int(st["samples"]), 4);  // refined progressively once still

  Image before = readImage(dir.file("before_swap.png")), after = readImage(dir.file("after.png"));
  ASSERT_EQ(before.pixels.size(), after.pixels.size());
  EXPECT_GT(meanAbsDiff(before, after), 0.01) << "the sky swap should change the image";

  // The saved shot renders headless to the same image.
  ASSERT_TRUE(fs::exists(dir.file("saved_shot.json")));
  ASSERT_EQ(run(std::string(TERRAMARCH_BINARY) + " render " + dir.file("saved_shot.json") + " -o " +
                dir.file("headless.png") + " -q"),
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
