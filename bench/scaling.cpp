#include "scaling.h"

#include "median.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/memory.h"
#include "render/camera.h"
#include "render/session.h"
#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

namespace {

using Clock = std::chrono::steady_clock;

// The median frames of several variants on one renderer (1 spp each), alternated within
// each of reps rounds after a warm-up render of every one (compile, JIT, bakes on first
// use), so that a drift of the machine's speed spreads over them all.
std::vector<double> alternatedMedians(Renderer& renderer, const std::vector<Scene>& variants,
                                      int reps) {
  for (const Scene& s : variants) renderer.render(s);
  std::vector<std::vector<double>> ms(variants.size());
  for (int r = 0; r < reps; ++r)
    for (size_t i = 0; i < variants.size(); ++i)
      ms[i].push_back(renderer.render(variants[i]).stats.frameMs);
  std::vector<double> out;
  for (const auto& m : ms) out.push_back(median(m));
  return out;
}

struct Rows {
  std::ostringstream csv;
  void add(const std::string& table, const std::string& variable, double value, double frameMs,
           const std::string& note = "") {
    csv << table << ',' << variable << ',' << value << ',' << frameMs << ',' << note << '\n';
  }
};

// Raw float samples (.r32): the loader keeps their values, the scene maps them by its
// height range.
void writeR32(const std::string& path, const Heightfield& hf) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(hf.values.data()),
            std::streamsize(hf.values.size() * sizeof(float)));
  if (!out) throw InputError(path, "cannot write the resampled heightmap");
}

// n places on the ground ahead of the camera, spread across the view between 500 and
// 1500 m away.
std::vector<glm::dvec3> placesInView(const Session& session, int n) {
  const Scene& s = session.scene();
  const CameraBasis cam = makeCamera(s.camera);
  const TerrainAsset& t = session.terrain();
  std::vector<glm::dvec3> out;
  for (int i = 0; i < n; ++i) {
    const double along = 500.0 + 1000.0 * ((i * 7) % 16) / 15.0;
    const double across = (double((i * 5) % 9) / 8.0 - 0.5) * 0.7 * along;
    glm::dvec3 p = s.camera.position + cam.forward * along + cam.right * across;
    p.y = surfaceHeight(t.heightfield, t.frame, p.x, p.z);
    out.push_back(p);
  }
  return out;
}

}  // namespace

void runScaling(GLContext& context, const std::string& sourceDir, const std::string& workDir,
                int reps, const std::string& csvPath) {
  Rows rows;
  const std::string defaultScene = sourceDir + "/scenes/default.json";
  std::printf(
      "renderer: %s; 1 spp, median of %d alternated rounds after a warm-up render of each "
      "variant\n",
      context.renderer().c_str(), reps);

  {
    Session session(loadSceneAssets(defaultScene, {"render.spp=1"}, kUnboundedWork), context);
    Renderer& renderer = session.renderer();
    auto at640 = [&] {
      Scene s = session.scene();
      s.render.width = 640;
      s.render.height = 360;
      return s;
    };

    std::printf(
        "\n### Resolution (scenes/default.json)\n\n| size | frame ms | ns per pixel "
        "|\n|---|---|---|\n");
    const std::vector<glm::ivec2> sizes = {
        {320, 180}, {640, 360}, {960, 540}, {1280, 720}, {1920, 1080}};
    std::vector<Scene> variants;
    for (const glm::ivec2& wh : sizes) {
      Scene s = session.scene();
      s.render.width = wh.x;
      s.render.height = wh.y;
      variants.push_back(s);
    }
    std::vector<double> ms = alternatedMedians(renderer, variants, reps);
    for (size_t i = 0; i < sizes.size(); ++i) {
      const int pixels = sizes[i].x * sizes[i].y;
      std::printf("| %dx%d | %.1f | %.0f |\n", sizes[i].x, sizes[i].y, ms[i], 1e6 * ms[i] / pixels);
      rows.add("resolution", std::to_string(sizes[i].x) + "x" + std::to_string(sizes[i].y), pixels,
               ms[i]);
    }

    std::printf(
        "\n### SDF objects (spheres of 20 m on the ground in view; 640x360)\n\n"
        "| objects | frame ms |\n|---|---|\n");
    const std::vector<glm::dvec3> places = placesInView(session, 32);
    const std::vector<int> objectCounts = {0, 1, 2, 4, 8, 16, 32};
    variants.clear();
    for (int n : objectCounts) {
      Scene s = at640();
      if (n > 0 && s.materials.empty()) s.materials.push_back(MaterialDesc{.name = "white"});
      for (int i = 0; i < n; ++i) {
        SdfObjectDesc o;
        o.type = SdfType::Sphere;
        o.radiusMetres = 20.0;
        o.position = places[size_t(i)] + glm::dvec3(0.0, 18.0, 0.0);
        s.objects.push_back(o);
      }
      variants.push_back(s);
    }
    ms = alternatedMedians(renderer, variants, reps);
    for (size_t i = 0; i < objectCounts.size(); ++i) {
      std::printf("| %d | %.1f |\n", objectCounts[i], ms[i]);
      rows.add("objects", std::to_string(objectCounts[i]), objectCounts[i], ms[i]);
    }

    std::printf(
        "\n### Point lights (15 m above the ground in view, 400 m range; 640x360)\n\n"
        "| lights | frame ms |\n|---|---|\n");
    const std::vector<int> lightCounts = {0, 1, 2, 4, 8};
    variants.clear();
    for (int n : lightCounts) {
      Scene s = at640();
      for (int i = 0; i < n; ++i) {
        LightDesc l;
        l.position = places[size_t(i)] + glm::dvec3(0.0, 15.0, 0.0);
        l.intensity = 2e5;
        l.rangeMetres = 400.0;
        l.radiusMetres = 2.0;
        s.lights.push_back(l);
      }
      variants.push_back(s);
    }
    ms = alternatedMedians(renderer, variants, reps);
    for (size_t i = 0; i < lightCounts.size(); ++i) {
      std::printf("| %d | %.1f |\n", lightCounts[i], ms[i]);
      rows.add("lights", std::to_string(lightCounts[i]), lightCounts[i], ms[i]);
    }
    std::fflush(stdout);
  }

  {
    Session session(
        loadSceneAssets(sourceDir + "/scenes/hero.json", {"render.spp=1"}, kUnboundedWork),
        context);
    std::printf(
        "\n### Bounce depth (scenes/hero.json: mirror, glass, metal; 640x360)\n\n"
        "| render.max_depth | frame ms |\n|---|---|\n");
    std::vector<Scene> variants;
    for (int depth = 0; depth <= 4; ++depth) {
      Scene s = session.scene();
      s.render.width = 640;
      s.render.height = 360;
      s.render.maxDepth = depth;
      variants.push_back(s);
    }
    const std::vector<double> ms = alternatedMedians(session.renderer(), variants, reps);
    for (int depth = 0; depth <= 4; ++depth) {
      std::printf("| %d | %.1f |\n", depth, ms[size_t(depth)]);
      rows.add("bounces", std::to_string(depth), depth, ms[size_t(depth)]);
    }
    std::fflush(stdout);
  }

  std::printf(
      "\n### Heightmap size (the default map resampled over the same 4096 m; 640x360)\n\n"
      "| samples | method | prepare s | of it bake s | upload ms | frame ms | steps/ray | resident "
      "MiB |\n"
      "|---|---|---|---|---|---|---|---|\n");
  std::filesystem::create_directories(workDir);
  const Heightfield source = loadHeightfield(sourceDir + "/textures/alpine_1025.png");
  for (int n : {257, 513, 1025, 2049, 4097, 8193}) {
    const std::string path = workDir + "/alpine_" + std::to_string(n) + ".r32";
    writeR32(path, n == source.width ? source : resampleHeightfield(source, n, n));
    for (MarchMethod method : {MarchMethod::Cone, MarchMethod::MaxMip}) {
      if (method == MarchMethod::Cone && n > 4097) {
        std::printf("| %d² | cone | not run: the bake takes minutes at this size | | | | | |\n", n);
        continue;
      }
      const auto t0 = Clock::now();
      LoadedScene loaded = loadSceneAssets(
          defaultScene,
          {"render.spp=1", "render.width=640", "render.height=360", "terrain.heightmap=" + path,
           std::string("render.method=") + (method == MarchMethod::Cone ? "cone" : "maxmip")});
      const double prepareS = std::chrono::duration<double>(Clock::now() - t0).count();
      const double bakeS = (loaded.terrain.coneBakeMs + loaded.terrain.maxMipBuildMs) / 1000.0;
      const bool cached = method == MarchMethod::Cone && loaded.terrain.coneFromCache;
      Session session(std::move(loaded), context);
      Scene s = session.scene();
      const RenderOutput first = session.renderer().render(s);
      const double ms = alternatedMedians(session.renderer(), {s}, reps)[0];
      std::printf("| %d² | %s | %.2f | %.2f%s | %.0f | %.1f | %.1f | %.0f |\n", n,
                  method == MarchMethod::Cone ? "cone" : "maxmip", prepareS, bakeS,
                  cached ? " (cached)" : "", first.stats.uploadMs, ms, first.stats.stepsMean,
                  residentMebibytes());
      rows.add(method == MarchMethod::Cone ? "heightmap_cone" : "heightmap_maxmip",
               std::to_string(n), double(n) * n, ms, cached ? "cone map from cache" : "");
      std::fflush(stdout);
    }
    std::filesystem::remove(path);
  }
  if (!csvPath.empty())
    writeFileAtomically(csvPath, "table,variable,value,frame_ms,note\n" + rows.csv.str());
}

}  // namespace terra
