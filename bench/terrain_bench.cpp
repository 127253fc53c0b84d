// terramarch-bench: run time against error for every terrain march method over a range
// of budgets, side by side in one process on one GL context. For every shot and every
// (method, budget) it renders the primary rays (1 spp, shading and shadows included)
// several times, takes the median glFinish-bracketed frame time, and measures holes,
// false hits and depth error against the exact CPU reference (render/accuracy.h).
//
//   build/terramarch-bench [--width 320] [--height 180] [--reps 3] [--json out/bench.json]
//                          [--csv out/bench.csv] [--quick]
//   build/terramarch-bench --profile SCENE... [--width 640] [--height 360] [--reps 5]
//   build/terramarch-bench --scaling [--reps 3] [--csv out/scaling.csv] [--work DIR]
//
// --profile instead reports where each scene's frame time goes, feature by feature
// (bench/profile.h); --scaling, how the frame time grows with resolution, heightmap size,
// objects, lights and bounces (bench/scaling.h).
// --csv writes one row per (shot, method, budget) and, beside it, FILE-summary.csv: one
// row per (method, budget) over all shots (time summed, holes per megapixel over all
// pixels, depth error the worst), with the Pareto front of time against both errors
// marked. tools/plot-bench.sh draws that summary. --quick runs one shot and a few
// configurations (the test suite's check that the pipeline works).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "median.h"
#include "profile.h"
#include "scaling.h"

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
  int steps;            // 0: the method's default budget
  int binarySteps = 8;  // relaxed_binary's knob: bisections of the last step
  bool operator==(const Config& o) const {
    return method == o.method && steps == o.steps &&
           (method != MarchMethod::RelaxedBinary || binarySteps == o.binarySteps);
  }
  // The per-shot table's: "4112 (default)", "32", for relaxed_binary "4112 (default), b4".
  std::string budgetLabel(int budget) const {
    std::string s = std::to_string(budget) + (steps ? "" : " (default)");
    if (method == MarchMethod::RelaxedBinary) s += ", b" + std::to_string(binarySteps);
    return s;
  }
  // "default", "32", or for relaxed_binary "default/b4": the budget, then the bisections.
  std::string label() const {
    std::string s = steps ? std::to_string(steps) : "default";
    if (method == MarchMethod::RelaxedBinary) s += "/b" + std::to_string(binarySteps);
    return s;
  }
};

struct Result {
  std::string shot;
  Config config;
  int budget = 0;  // the budget the render used
  double medianMs = 0.0;
  double stepsMean = 0.0;
  int stepsMax = 0;
  long exhausted = 0;
  long pixels = 0;
  AccuracyReport acc;
  bool exact() const {
    return acc.holes == 0 && acc.falseHits == 0 && acc.depthErrorMaxTexels <= 0.05;
  }
};

// One (method, budget) over all shots.
struct Summary {
  Config config;
  double totalMs = 0.0;
  long pixels = 0, holes = 0, falseHits = 0, exhausted = 0;
  double depthErrorMax = 0.0;
  int stepsMax = 0;
  bool pareto = false;
  double holesPerMegapixel() const { return 1e6 * double(holes) / double(std::max(pixels, 1L)); }
};

// Marks the summaries that no other beats on time, holes and depth error together.
void markPareto(std::vector<Summary>& all) {
  for (Summary& a : all) {
    a.pareto = true;
    for (const Summary& b : all) {
      if (&a == &b) continue;
      const bool noWorse = b.totalMs <= a.totalMs &&
                           b.holesPerMegapixel() <= a.holesPerMegapixel() &&
                           b.depthErrorMax <= a.depthErrorMax;
      const bool better = b.totalMs < a.totalMs || b.holesPerMegapixel() < a.holesPerMegapixel() ||
                          b.depthErrorMax < a.depthErrorMax;
      if (noWorse && better) a.pareto = false;
    }
  }
}

std::string csvLine(const std::vector<std::string>& cells) {
  std::string out;
  for (const auto& c : cells) out += (out.empty() ? "" : ",") + c;
  return out + "\n";
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  int width = 0, height = 0, reps = 0;
  bool quick = false, scaling = false;
  std::vector<std::string> profileScenes;
  bool uber = false;
  std::string jsonPath, csvPath, workDir;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw InputError(a, "option needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: terramarch-bench [--width W] [--height H] [--reps N] [--json FILE] [--csv FILE] "
          "[--quick]\n"
          "Time against error for every terrain march method over a range of budgets, on the\n"
          "bench shots, against the exact CPU reference (docs/benchmarks.md).\n"
          "  --csv FILE   one row per shot and configuration, and FILE-summary.csv with the\n"
          "               Pareto front (tools/plot-bench.sh draws it)\n"
          "  --quick      one shot and a few configurations\n"
          "       terramarch-bench --profile SCENE... [--width W] [--height H] [--reps N]\n"
          "Each scene's frame time, feature by feature: the cost of each feature it uses,\n"
          "compiled out in turn (default 640x360, 5 alternated rounds).\n"
          "       terramarch-bench --uber SCENE... [--width W] [--height H] [--reps N]\n"
          "Each scene's specialized program against one with every feature compiled in and\n"
          "switched by uniform: their frame times and the largest image difference.\n"
          "       terramarch-bench --scaling [--reps N] [--csv FILE] [--work DIR]\n"
          "The default scene's frame time against resolution, heightmap size (resampled maps\n"
          "written to DIR, default the system's temporary folder), objects, lights and the\n"
          "hero's bounce depth.\n");
      return kExitOk;
    }
    if (a == "--version") {
      std::printf("terramarch-bench %s\n", TERRAMARCH_VERSION);
      return kExitOk;
    }
    try {
      if (a == "--width")
        width = std::stoi(next());
      else if (a == "--height")
        height = std::stoi(next());
      else if (a == "--reps")
        reps = std::max(1, std::stoi(next()));
      else if (a == "--json")
        jsonPath = next();
      else if (a == "--csv")
        csvPath = next();
      else if (a == "--quick")
        quick = true;
      else if (a == "--scaling")
        scaling = true;
      else if (a == "--work")
        workDir = next();
      else if (a == "--profile")
        profileScenes.push_back(next());
      else if (a == "--uber")
        uber = true, profileScenes.push_back(next());
      else if (!profileScenes.empty() && !a.starts_with("-"))
        profileScenes.push_back(a);
      else
        throw InputError(a, "unknown option");
    } catch (const std::logic_error&) {
      std::fprintf(stderr, "terramarch-bench: %s: expected a number\n", a.c_str());
      return kExitInput;
    } catch (const InputError& e) {
      std::fprintf(stderr,
                   "terramarch-bench: %s\nusage: terramarch-bench [--width W] [--height H] "
                   "[--reps N] [--json FILE] [--csv FILE] [--quick]\n",
                   e.what());
      return kExitInput;
    }
  }
  if (scaling)
    return exitStatusOf("terramarch-bench", [&] {
      auto context = createHeadlessContext(GLBackend::OSMesa);
      runScaling(*context, TERRAMARCH_SOURCE_DIR,
                 workDir.empty()
                     ? (std::filesystem::temp_directory_path() / "terramarch-scaling").string()
                     : workDir,
                 reps ? reps : 3, csvPath);
    });
  if (!profileScenes.empty())
    return exitStatusOf("terramarch-bench", [&] {
      auto context = createHeadlessContext(GLBackend::OSMesa);
      runProfile(*context, profileScenes, width ? width : 640, height ? height : 360,
                 reps ? reps : 5, uber);
    });
  if (!width) width = 320;
  if (!height) height = 180;
  if (!reps) reps = 3;
  const std::string root = TERRAMARCH_SOURCE_DIR;
  std::vector<std::pair<std::string, std::string>> shots = {
      {"horizon (grazing)", "scenes/tests/hills_grazing.json"},
      {"top-down", "scenes/tests/alpine_topdown.json"},
      {"cliff close up", "scenes/tests/alpine_cliff.json"},
      {"far mountains", "scenes/tests/alpine_overview.json"},
      {"real DEM: Puget Sound", "scenes/tests/puget_sound.json"},
      {"real DEM: St Helens", "scenes/tests/st_helens_closeup.json"},
  };
  std::vector<Config> configs = {{MarchMethod::Cone, 0},
                                 {MarchMethod::Cone, 32},
                                 {MarchMethod::Cone, 16},
                                 {MarchMethod::Cone, 8},
                                 {MarchMethod::MaxMip, 0},
                                 {MarchMethod::MaxMip, 48},
                                 {MarchMethod::MaxMip, 24},
                                 {MarchMethod::Pom, 16},
                                 {MarchMethod::Pom, 64},
                                 {MarchMethod::Pom, 256},
                                 {MarchMethod::Pom, 1024},
                                 {MarchMethod::Linear, 64},
                                 {MarchMethod::Linear, 256},
                                 {MarchMethod::Linear, 1024},
                                 {MarchMethod::Linear, 4096},
                                 {MarchMethod::Relaxed, 0},
                                 {MarchMethod::Relaxed, 32},
                                 {MarchMethod::Relaxed, 16},
                                 {MarchMethod::RelaxedBinary, 0, 16},
                                 {MarchMethod::RelaxedBinary, 0, 8},
                                 {MarchMethod::RelaxedBinary, 0, 4},
                                 {MarchMethod::RelaxedBinary, 0, 2}};
  if (quick) {
    shots.resize(1);
    configs = {{MarchMethod::Cone, 0},    {MarchMethod::MaxMip, 0},
               {MarchMethod::Pom, 16},    {MarchMethod::Linear, 64},
               {MarchMethod::Relaxed, 0}, {MarchMethod::RelaxedBinary, 0, 8}};
  }
  return exitStatusOf("terramarch-bench", [&] {
    if (!csvPath.empty()) checkOutputPath(csvPath);
    if (!jsonPath.empty()) checkOutputPath(jsonPath);
    auto context = createHeadlessContext(GLBackend::OSMesa);
    std::vector<Result> results;
    std::printf("renderer: %s; %dx%d, 1 spp, median of %d\n\n", context->renderer().c_str(), width,
                height, reps);
    std::printf(
        "| shot | method | steps | median ms | steps/ray | steps max | holes | false hits | max "
        "err (texel) | mean err (texel) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& [label, rel] : shots) {
      const std::string path = root + "/" + rel;
      Scene base = loadScene(path, {"render.width=" + std::to_string(width),
                                    "render.height=" + std::to_string(height), "render.spp=1"});
      if (!base.terrain.heightmap.empty() && !fs::exists(base.terrain.heightmap)) {
        std::printf("| %s | skipped: %s missing | | | | | | | | |\n", label.c_str(),
                    base.terrain.heightmap.c_str());
        continue;
      }
      Session session(loadSceneAssets(base, TerrainAccel::all()), *context);
      Renderer& renderer = session.renderer();
      const TerrainAsset& asset = session.terrain();
      for (const Config& c : configs) {
        Scene s = session.scene();
        s.render.method = c.method;
        s.render.steps = c.steps;
        s.render.binarySteps = c.binarySteps;
        std::vector<double> times;
        RenderOutput first;
        renderer.render(s);  // warm: compile and first-touch outside the timing
        for (int r = 0; r < reps; ++r) {
          RenderOutput o = renderer.render(s);
          times.push_back(o.stats.frameMs);
          if (r == 0) first = std::move(o);
        }
        Result res;
        res.shot = label;
        res.config = c;
        res.budget = first.stats.steps;
        res.medianMs = median(times);
        res.stepsMean = first.stats.stepsMean;
        res.stepsMax = first.stats.stepsMax;
        res.exhausted = first.stats.budgetExhausted;
        res.pixels = long(width) * height;
        res.acc = measureAccuracy(s, asset.heightfield, asset.frame, first.aux);
        std::printf("| %s | %s | %s | %.1f | %.1f | %d | %ld | %ld | %.4g | %.3g |\n",
                    label.c_str(), methodName(c.method), c.budgetLabel(res.budget).c_str(),
                    res.medianMs, res.stepsMean, res.stepsMax, res.acc.holes, res.acc.falseHits,
                    res.acc.depthErrorMaxTexels, res.acc.depthErrorMeanTexels);
        std::fflush(stdout);
        results.push_back(res);
      }
    }

    std::vector<Summary> summaries;
    for (const Config& c : configs) {
      Summary sm;
      sm.config = c;
      for (const Result& r : results) {
        if (!(r.config == c)) continue;
        sm.totalMs += r.medianMs;
        sm.pixels += r.pixels;
        sm.holes += r.acc.holes;
        sm.falseHits += r.acc.falseHits;
        sm.exhausted += r.exhausted;
        sm.depthErrorMax = std::max(sm.depthErrorMax, r.acc.depthErrorMaxTexels);
        sm.stepsMax = std::max(sm.stepsMax, r.stepsMax);
      }
      summaries.push_back(sm);
    }
    markPareto(summaries);
    std::printf(
        "\nAll shots together (time summed over the shots' medians; * = on the Pareto front of "
        "time, holes and depth error):\n\n| method | steps | total ms | holes per Mpix | false "
        "hits | max err (texel) | steps max | out of budget | |\n|---|---|---|---|---|---|---|---|"
        "---|\n");
    for (const Summary& sm : summaries)
      std::printf("| %s | %s | %.1f | %.0f | %ld | %.4g | %d | %ld | %s |\n",
                  methodName(sm.config.method), sm.config.label().c_str(), sm.totalMs,
                  sm.holesPerMegapixel(), sm.falseHits, sm.depthErrorMax, sm.stepsMax, sm.exhausted,
                  sm.pareto ? "*" : "");

    if (!csvPath.empty()) {
      std::string csv =
          csvLine({"shot", "method", "steps", "budget", "median_ms", "steps_mean", "steps_max",
                   "budget_exhausted", "holes", "holes_per_mpix", "false_hits",
                   "depth_error_max_texels", "depth_error_mean_texels"});
      for (const Result& r : results)
        csv += csvLine(
            {"\"" + r.shot + "\"", methodName(r.config.method), r.config.label(),
             std::to_string(r.budget), num(r.medianMs), num(r.stepsMean),
             std::to_string(r.stepsMax), std::to_string(r.exhausted), std::to_string(r.acc.holes),
             num(1e6 * double(r.acc.holes) / double(r.pixels)), std::to_string(r.acc.falseHits),
             num(r.acc.depthErrorMaxTexels), num(r.acc.depthErrorMeanTexels)});
      std::string summary =
          csvLine({"method", "steps", "total_ms", "holes_per_mpix", "false_hits",
                   "depth_error_max_texels", "steps_max", "budget_exhausted", "pareto"});
      for (const Summary& sm : summaries)
        summary += csvLine({methodName(sm.config.method), sm.config.label(), num(sm.totalMs),
                            num(sm.holesPerMegapixel()), std::to_string(sm.falseHits),
                            num(sm.depthErrorMax), std::to_string(sm.stepsMax),
                            std::to_string(sm.exhausted), sm.pareto ? "1" : "0"});
      const fs::path p(csvPath);
      const std::string summaryPath =
          (p.parent_path() / (p.stem().string() + "-summary" + p.extension().string())).string();
      writeFileAtomically(csvPath, csv);
      writeFileAtomically(summaryPath, summary);
    }
    if (!jsonPath.empty()) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& r : results)
        j.push_back({{"shot", r.shot},
                     {"method", methodName(r.config.method)},
                     {"steps", r.budget},
                     {"median_ms", r.medianMs},
                     {"steps_mean", r.stepsMean},
                     {"steps_max", r.stepsMax},
                     {"budget_exhausted", r.exhausted},
                     {"holes", r.acc.holes},
                     {"false_hits", r.acc.falseHits},
                     {"depth_error_max_texels", r.acc.depthErrorMaxTexels},
                     {"depth_error_mean_texels", r.acc.depthErrorMeanTexels}});
      writeFileAtomically(jsonPath, j.dump(2) + "\n");
    }
  });
}
