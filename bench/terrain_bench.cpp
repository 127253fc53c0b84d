// terramarch-bench: run time against error for each terrain march method, side by side
// in one process on one GL context. For every shot and every (method, budget) it
// renders the primary rays (1 spp, shading and shadows included) several times, takes
// the median glFinish-bracketed frame time, and measures holes and depth error against
// the exact CPU reference.
//
//   build/terramarch-bench [--width 480] [--height 270] [--reps 5] [--json out/bench.json]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "gl/context.h"
#include "render/accuracy.h"
#include "render/session.h"
#include "scene/enums.h"
#include "scene/scene.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

struct Config {
  MarchMethod method;
  int steps;
};

struct Result {
  std::string shot;
  Config config;
  double medianMs = 0.0;
  double stepsMean = 0.0;
  AccuracyReport acc;
  bool exact() const {
    return acc.holes == 0 && acc.falseHits == 0 && acc.depthErrorMaxTexels <= 0.05;
  }
};

}  // namespace

int main(int argc, char** argv) {
  int width = 480, height = 270, reps = 5;
  std::string jsonPath;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--width")
      width = std::stoi(next());
    else if (a == "--height")
      height = std::stoi(next());
    else if (a == "--reps")
      reps = std::max(1, std::stoi(next()));
    else if (a == "--json")
      jsonPath = next();
    else {
      std::fprintf(stderr,
                   "usage: terramarch-bench [--width W] [--height H] [--reps N] [--json FILE]\n");
      return kExitInput;
    }
  }
  const std::string root = TERRAMARCH_SOURCE_DIR;
  const std::vector<std::pair<std::string, std::string>> shots = {
      {"horizon (grazing)", "scenes/tests/hills_grazing.json"},
      {"top-down", "scenes/tests/alpine_topdown.json"},
      {"cliff close up", "scenes/tests/alpine_cliff.json"},
      {"far mountains", "scenes/tests/alpine_overview.json"},
      {"real DEM: Puget Sound", "scenes/tests/puget_sound.json"},
      {"real DEM: St Helens", "scenes/tests/st_helens_closeup.json"},
  };
  const std::vector<Config> configs = {{MarchMethod::Cone, 0},     {MarchMethod::Pom, 64},
                                       {MarchMethod::Pom, 256},    {MarchMethod::Pom, 1024},
                                       {MarchMethod::Linear, 256}, {MarchMethod::Linear, 1024},
                                       {MarchMethod::Linear, 4096}};
  try {
    auto context = createHeadlessContext(GLBackend::OSMesa);
    std::vector<Result> results;
    std::printf("renderer: %s; %dx%d, 1 spp, median of %d\n\n", context->renderer().c_str(), width,
                height, reps);
    std::printf(
        "| shot | method | steps | median ms | steps/ray | holes | false hits | max err (texel) | "
        "mean err (texel) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& [label, rel] : shots) {
      const std::string path = root + "/" + rel;
      Scene base = loadScene(path, {"render.width=" + std::to_string(width),
                                    "render.height=" + std::to_string(height), "render.spp=1"});
      if (!base.terrain.heightmap.empty() && !fs::exists(base.terrain.heightmap)) {
        std::printf("| %s | skipped: %s missing | | | | | | | |\n", label.c_str(),
                    base.terrain.heightmap.c_str());
        continue;
      }
      Scene coneScene = base;
      coneScene.render.method = MarchMethod::Cone;  // loads the cones; the others ignore them
      Session session(loadSceneAssets(coneScene), *context);
      Renderer& renderer = session.renderer();
      const TerrainAsset& asset = session.terrain();
      for (const Config& c : configs) {
        Scene s = session.scene();
        s.render.method = c.method;
        s.render.steps = c.steps;
        std::vector<double> times;
        RenderOutput first;
        renderer.render(s);  // warm: compile and first-touch outside the timing
        for (int r = 0; r < reps; ++r) {
          RenderOutput o = renderer.render(s);
          times.push_back(o.stats.frameMs);
          if (r == 0) first = std::move(o);
        }
        std::sort(times.begin(), times.end());
        Result res;
        res.shot = label;
        res.config = {c.method, first.stats.steps};
        res.medianMs = times[times.size() / 2];
        res.stepsMean = first.stats.stepsMean;
        res.acc = measureAccuracy(s, asset.heightfield, asset.frame, first.aux);
        std::printf("| %s | %s | %d | %.1f | %.1f | %ld | %ld | %.4g | %.3g |\n", label.c_str(),
                    methodName(c.method), res.config.steps, res.medianMs, res.stepsMean,
                    res.acc.holes, res.acc.falseHits, res.acc.depthErrorMaxTexels,
                    res.acc.depthErrorMeanTexels);
        std::fflush(stdout);
        results.push_back(res);
      }
    }
    // Speed-up of cone at equal accuracy: against the cheapest config of each other method
    // that is as exact (0 holes, 0 false hits, max error <= 0.05 texel); where none is,
    // against its most expensive config, which bounds the speed-up from below.
    std::printf(
        "\n| shot | cone ms | pom: ms (config) | cone speed-up vs pom | linear: ms (config) | cone "
        "speed-up vs linear |\n");
    std::printf("|---|---|---|---|---|---|\n");
    nlohmann::json j = nlohmann::json::array();
    for (const auto& [label, rel] : shots) {
      const Result* cone = nullptr;
      for (const auto& r : results)
        if (r.shot == label && r.config.method == MarchMethod::Cone) cone = &r;
      if (!cone) continue;
      auto pick = [&](MarchMethod m, std::string& note) -> const Result* {
        const Result* best = nullptr;
        const Result* last = nullptr;
        for (const auto& r : results) {
          if (r.shot != label || r.config.method != m) continue;
          last = &r;
          if (r.exact() && (!best || r.medianMs < best->medianMs)) best = &r;
        }
        note = best ? "equal accuracy" : "never exact; lower bound";
        return best ? best : last;
      };
      std::string pomNote, linNote;
      const Result* pom = pick(MarchMethod::Pom, pomNote);
      const Result* lin = pick(MarchMethod::Linear, linNote);
      std::printf("| %s | %.1f | %.1f (%d steps, %s) | %.1fx | %.1f (%d steps, %s) | %.1fx |\n",
                  label.c_str(), cone->medianMs, pom->medianMs, pom->config.steps, pomNote.c_str(),
                  pom->medianMs / cone->medianMs, lin->medianMs, lin->config.steps, linNote.c_str(),
                  lin->medianMs / cone->medianMs);
      for (const auto& r : results) {
        if (r.shot != label) continue;
        j.push_back({{"shot", r.shot},
                     {"method", methodName(r.config.method)},
                     {"steps", r.config.steps},
                     {"median_ms", r.medianMs},
                     {"steps_mean", r.stepsMean},
                     {"holes", r.acc.holes},
                     {"false_hits", r.acc.falseHits},
                     {"depth_error_max_texels", r.acc.depthErrorMaxTexels},
                     {"depth_error_mean_texels", r.acc.depthErrorMeanTexels}});
      }
    }
    if (!jsonPath.empty()) writeFileAtomically(jsonPath, j.dump(2) + "\n");
  } catch (const InputError& e) {
    std::fprintf(stderr, "terramarch-bench: %s\n", e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terramarch-bench: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}
