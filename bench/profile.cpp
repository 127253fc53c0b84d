#include "profile.h"

#include "median.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "render/features.h"
#include "render/session.h"

namespace terra {

namespace {

// One way of rendering the scene less: a feature compiled out, or the bounces cut.
struct Variant {
  std::string name;
  FeatureMask disabled = 0;
  bool noBounces = false;
};

}  // namespace

void runProfile(GLContext& context, const std::vector<std::string>& scenePaths, int width,
                int height, int reps) {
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
      {"SDF objects (trace, shading, soft shadows)", kFeatureSdf},
  };
  // Every scene is read before anything is printed: a bad one is refused first.
  std::vector<Scene> scenes;
  for (const std::string& path : scenePaths)
    scenes.push_back(loadScene(path, {"render.width=" + std::to_string(width),
                                      "render.height=" + std::to_string(height), "render.spp=1"}));
  std::printf("renderer: %s; %dx%d, 1 spp, median of %d alternated rounds\n",
              context.renderer().c_str(), width, height, reps);
  for (size_t sceneIndex = 0; sceneIndex < scenes.size(); ++sceneIndex) {
    const std::string& path = scenePaths[sceneIndex];
    Scene& authored = scenes[sceneIndex];
    if (!authored.terrain.heightmap.empty() &&
        !std::filesystem::exists(authored.terrain.heightmap)) {
      std::printf("\n%s: skipped, %s is missing\n", path.c_str(),
                  authored.terrain.heightmap.c_str());
      continue;
    }
    Session session(loadSceneAssets(std::move(authored)), context);
    const Scene& base = session.scene();
    const FeatureMask used = featuresFor(base);
    std::vector<Variant> variants = {{"everything", 0}};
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

    auto sceneFor = [&](const Variant& v) {
      Scene s = base;
      s.render.disabledFeatures = v.disabled;
      if (v.noBounces) s.render.maxDepth = 0;
      return s;
    };
    std::vector<std::vector<double>> times(variants.size());
    for (const Variant& v : variants) session.renderer().render(sceneFor(v));  // compile, JIT
    for (int r = 0; r < reps; ++r)
      for (size_t i = 0; i < variants.size(); ++i)
        times[i].push_back(session.renderer().render(sceneFor(variants[i])).stats.frameMs);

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
}

}  // namespace terra
