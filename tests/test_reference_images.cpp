// Reference images: each scenes/tests/*.json as it is, and each showcase
// scenes/showcase/NAME.json and the hero (scenes/hero.json) at 240x135 and 4 spp (as
// showcase_NAME, showcase_hero), compared with
// tests/references/NAME.png under its own tolerance (tests/references/tolerances.json).
// Regenerate after an intended change with: tools/update-references.sh
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/tonemap.h"
#include "gl_fixture.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

constexpr const char* kShowcasePrefix = "showcase_";
// The showcases' reference size; tools/update-references.sh uses the same.
const SceneOverrides kShowcaseSets = {"render.width=240", "render.height=135", "render.spp=4"};

std::vector<std::string> testScenes() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(test::sourcePath("scenes/tests")))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  for (const auto& e : fs::directory_iterator(test::sourcePath("scenes/showcase")))
    if (e.path().extension() == ".json")
      names.push_back(kShowcasePrefix + e.path().stem().string());
  names.push_back(kShowcasePrefix + std::string("hero"));  // scenes/hero.json
  std::sort(names.begin(), names.end());
  return names;
}

struct Tolerance {
  double meanAbs = 0.5;         // mean |difference| over all channels, in 8-bit steps
  double fractionOver = 0.002;  // fraction of pixels whose largest channel difference > threshold
  int threshold = 8;            // 8-bit steps
};

Tolerance toleranceFor(const std::string& name) {
  std::ifstream in(test::sourcePath("tests/references/tolerances.json"));
  Tolerance t;
  if (!in) return t;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, true, true);
  auto apply = [&](const nlohmann::json& o) {
    t.meanAbs = o.value("mean_abs", t.meanAbs);
    t.fractionOver = o.value("fraction_over", t.fractionOver);
    t.threshold = o.value("threshold", t.threshold);
  };
  if (j.contains("default")) apply(j["default"]);
  if (j.contains("scenes") && j["scenes"].contains(name)) apply(j["scenes"][name]);
  return t;
}

}  // namespace

class ReferenceImage : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceImage, MatchesWithinTolerance) {
  const std::string name = GetParam();
  const bool showcase = name.rfind(kShowcasePrefix, 0) == 0;
  const std::string stem = showcase ? name.substr(9) : name;
  const std::string scenePath = !showcase ? test::sourcePath("scenes/tests/" + name + ".json")
                                : stem == "hero"
                                    ? test::sourcePath("scenes/hero.json")
                                    : test::sourcePath("scenes/showcase/" + stem + ".json");
  const Scene authored = loadScene(scenePath, showcase ? kShowcaseSets : SceneOverrides{});
  for (const std::string& p : {authored.terrain.heightmap, authored.sky.cubemap})
    if (!p.empty() && !fs::exists(p) && p.find("shared/assets") != std::string::npos)
      GTEST_SKIP() << "shared asset missing: " << p;
  const LoadedScene loaded = loadSceneAssets(authored);
  const Scene& scene = loaded.scene;
  RenderOutput out = test::renderWithSky(scene, loaded.terrain, loaded.sky);
  // As the CLI writes it: render.auto_exposure adds its stops to render.exposure.
  const double stops =
      scene.render.exposure + (scene.render.autoExposure ? autoExposureStops(out.radiance) : 0.0);
  Image display = toDisplay(out.radiance, float(stops), scene.render.toneMap);
  const std::string refPath = test::sourcePath("tests/references/" + name + ".png");
  ASSERT_TRUE(fs::exists(refPath))
      << "no reference " << refPath << "; run tools/update-references.sh";
  Image ref = readImage(refPath);
  ASSERT_EQ(ref.width, display.width);
  ASSERT_EQ(ref.height, display.height);
  ASSERT_GE(ref.channels, 3);
  const Tolerance tol = toleranceFor(name);
  double sumAbs = 0.0;
  long over = 0;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        int a = int(std::lround(std::clamp(display.at(x, y, c), 0.0f, 1.0f) * 255.0f));
        int b = int(std::lround(ref.at(x, y, c) * 255.0f));
        sumAbs += std::abs(a - b);
        worst = std::max(worst, std::abs(a - b));
      }
      if (worst > tol.threshold) ++over;
    }
  const double meanAbs = sumAbs / double(ref.width * ref.height * 3);
  const double fraction = double(over) / double(ref.width * ref.height);
  if (meanAbs > tol.meanAbs || fraction > tol.fractionOver) {
    const std::string actual =
        (fs::temp_directory_path() / ("terramarch-actual-" + name + ".png")).string();
    writePng8(actual, display);
    ADD_FAILURE() << name << ": mean abs " << meanAbs << " (limit " << tol.meanAbs
                  << "), fraction over " << tol.threshold << ": " << fraction << " (limit "
                  << tol.fractionOver << "); actual image in " << actual;
  }
  EXPECT_EQ(out.stats.nanPixels, 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ReferenceImage, ::testing::ValuesIn(testScenes()),
                         [](const auto& info) { return info.param; });
