#include "profile.h"

#include "median.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/tonemap.h"
#include "render/features.h"
#include "render/session.h"

namespace terra {

namespace {

// The features that alone gained nothing measurable from compile-time removal.
constexpr FeatureMask kSwitchable = kFeatureFog | kFeatureColourMap | kFeatureLights |
                                    kFeatureCloudShadows | kFeatureMaterialTextures |
                                    kFeatureDetail;

// One way of rendering the scene less: a feature compiled out, or the bounces cut.
struct Variant {
  std::string name;
  FeatureMask disabled = 0;
  bool noBounces = false;
  bool uber = false;
};

// The largest difference between two renders' displayed images, in 1/255.
double displayedDifference(const RenderOutput& a, const RenderOutput& b, const Scene& s) {
  const Image da = toDisplay(a.radiance, float(s.render.exposure), s.render.toneMap);
  const Image db = toDisplay(b.radiance, float(s.render.exposure), s.render.toneMap);
  double worst = 0.0;
  for (size_t i = 0; i < da.pixels.size(); ++i)
    worst = std::max(worst, double(std::abs(da.pixels[i] - db.pixels[i])));
  return worst * 255.0;
}

}  // namespace

void runProfile(GLContext& context, const std::vector<std::string>& scenePaths, int width,
                int height, int reps, bool uber) {
  // The features worth their own line, in the order the table lists them.
  const std::vector<Variant> candidates = {
      {"sun shadows (terrain shadow map or rays)", kFeatureShadows},
      {"point and spot lights, with shadows", kFeatureLights},
      {"ambient occlusion", kFeatureAo},
      {"material textures", kFeatureMaterialTextures},
      {"micro-relief", kFeatureDetail},
      {"colour map", kFeatureColourMap},
      {"fog", kFeatureFog},
      {"aerial perspective", kFeatureAerialPerspective},
      {"water", kFeatureWater},
      {"apron beyond the edge", kFeatureSkirt},
      {"vegetation (terrain.scatter: trace, shadows, AO)", kFeatureScatter},
      {"cloud shadows", kFeatureCloudShadows},
      {"SDF objects (trace, shading, soft shadows)", kFeatureSdf},
  };
  // Every scene is read before anything is printed: a bad one is refused first.
  std::vector<Scene> scenes;
  for (const std::string& path : scenePaths)
    scenes.push_back(loadScene(path, {"render.width=" + std::to_string(width),
                                      "render.height=" + std::to_string(height), "render.spp=1"}));
  std::printf("renderer: %s; %dx%d, 1 spp, median of %d alternated rounds\n",
              context.renderer().c_str(), width, height, reps);
  if (uber)
    std::printf(
        "\n| scene | features used | specialized ms | uber ms | uber/specialized | max image "
        "difference (1/255) | six as uniforms ms | six/specialized |\n"
        "|---|---|---|---|---|---|---|---|\n");
  // For each feature, what compiling it out of the uber program saved, as a share of the
  // uber frame, over the scenes that do not use it.
  // Each feature's savings over the scenes not using it, in the order first seen.
  std::vector<std::pair<std::string, std::vector<double>>> uberSavings;
  for (size_t sceneIndex = 0; sceneIndex < scenes.size(); ++sceneIndex) {
    const std::string& path = scenePaths[sceneIndex];
    Scene& authored = scenes[sceneIndex];
    if (!authored.terrain.heightmap.empty() &&
        !std::filesystem::exists(authored.terrain.heightmap)) {
      std::printf("\n%s: skipped, %s is missing\n", path.c_str(),
                  authored.terrain.heightmap.c_str());
      continue;
    }
    // Timed over many renders: an auto method loads what a long job would (its cone map).
    Session session(loadSceneAssets(std::move(authored), std::nullopt, kUnboundedWork), context);
    const Scene& base = session.scene();
    const FeatureMask used = featuresFor(base);
    std::vector<Variant> variants = {{"everything", 0}};
    if (uber) {
      variants.push_back({"uber", 0, false, true});
      // The specialized program with only the features that gained nothing alone from
      // compile-time removal (docs/benchmarks.md) compiled in and switched by uniform:
      // what making them uniform switches would cost.
      // (With the scene's own SDF shapes.)
      const FeatureMask unusedShapes = kObjectCodeFeatures & ~used;
      variants.push_back(
          {"uber", (kUberFeatures & ~kSwitchable & ~used) | unusedShapes, false, true});
      // The uber program less one feature that the scene does not use: what compiling
      // that feature out saves.
      for (FeatureMask f = kUberFeatures & ~used; f; f &= f - 1) {
        const FeatureMask bit = f & ~(f - 1);
        std::string name = bit == kFeatureShadowMap   ? "the sun's shadow map"
                           : bit == kFeatureClampEdge ? "the clamped edge"
                                                      : std::to_string(bit);
        for (const Variant& v : candidates)
          if (v.disabled == bit) name = v.name;
        variants.push_back({name, bit, false, true});
      }
      if (used & kFeatureSdf)
        variants.push_back({"the SDF shapes (and repetition) that the scene's objects do not use",
                            unusedShapes, false, true});
    } else {
      FeatureMask allProfiled = 0;
      for (const Variant& v : candidates)
        if (used & v.disabled) {
          variants.push_back(v);
          allProfiled |= v.disabled;
        }
      const bool bounces = base.render.maxDepth > 0 && (used & (kFeatureSdf | kFeatureWater));
      if (bounces) variants.push_back({"reflection and refraction bounces", 0, true});
      variants.push_back(
          {"all of the above (what is left: march, shading, sky)", allProfiled, bounces});
    }

    auto sceneFor = [&](const Variant& v) {
      Scene s = base;
      s.render.disabledFeatures = v.disabled;
      if (v.noBounces) s.render.maxDepth = 0;
      s.render.uberShader = v.uber;
      return s;
    };
    // One untimed render of each (compile, JIT); the first two are kept, for --uber's
    // image comparison.
    std::vector<RenderOutput> warm;
    for (const Variant& v : variants) {
      RenderOutput o = session.renderer().render(sceneFor(v));
      if (warm.size() < 2) warm.push_back(std::move(o));
    }
    std::vector<std::vector<double>> times(variants.size());
    for (int r = 0; r < reps; ++r)
      for (size_t i = 0; i < variants.size(); ++i)
        times[i].push_back(session.renderer().render(sceneFor(variants[i])).stats.frameMs);

    if (uber) {
      const double a = median(times[0]), b = median(times[1]), c = median(times[2]);
      std::printf("| %s | %d of %d | %.1f | %.1f | %.2f | %.2f | %.1f | %.3f |\n", path.c_str(),
                  std::popcount(used & kUberFeatures), std::popcount(kUberFeatures), a, b,
                  b / std::max(a, 1e-9), displayedDifference(warm[0], warm[1], base), c,
                  c / std::max(a, 1e-9));
      std::fflush(stdout);
      for (size_t i = 3; i < variants.size(); ++i) {
        auto it = std::find_if(uberSavings.begin(), uberSavings.end(),
                               [&](const auto& e) { return e.first == variants[i].name; });
        if (it == uberSavings.end())
          it = uberSavings.insert(uberSavings.end(), {variants[i].name, {}});
        it->second.push_back((b - median(times[i])) / std::max(b, 1e-9));
      }
      continue;
    }
    const double full = median(times[0]);
    std::printf(
        "\n%s (%s): %.1f ms a frame\n\n| compiled out | frame ms | cost ms | share |\n"
        "|---|---|---|---|\n",
        path.c_str(), base.name.c_str(), full);
    for (size_t i = 1; i < variants.size(); ++i) {
      const double without = median(times[i]);
      std::printf("| %s | %.1f | %.1f | %.0f%% |\n", variants[i].name.c_str(), without,
                  full - without, 100.0 * (full - without) / std::max(full, 1e-9));
    }
    std::fflush(stdout);
  }
  if (uber && !uberSavings.empty()) {
    std::printf(
        "\n| compiled out of the uber program | scenes not using it | median saving | range "
        "|\n|---|---|---|---|\n");
    for (auto& [name, savings] : uberSavings) {
      std::sort(savings.begin(), savings.end());
      std::printf("| %s | %zu | %.0f%% | %.0f%% to %.0f%% |\n", name.c_str(), savings.size(),
                  100.0 * median(savings), 100.0 * savings.front(), 100.0 * savings.back());
    }
  }
}

}  // namespace terra
