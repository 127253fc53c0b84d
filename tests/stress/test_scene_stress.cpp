// The scene under stress: translated far from the origin, every object type at the ends
// of its size range, every fractal at the ends of its iterations, fog at the ends of its
// ranges, and 1 and 4096 samples a pixel. Every render must be free of NaN and
// deterministic; objects are checked against the CPU reference where it applies, and the
// image against the untranslated one.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "core/error.h"
#include "gl_fixture.h"
#include "render/accuracy.h"
#include "render/render_stats.h"
#include "test_util.h"

using namespace terra;

namespace {

LoadedScene loadText(const std::string& text) {
  return loadSceneAssets(parseScene(text, "stress.json", test::sourcePath("scenes")));
}

RenderOutput render(const LoadedScene& l) {
  return test::renderWithSky(l.scene, l.terrain, l.sky);
}

long differingValues(const Image& a, const Image& b) {
  long n = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i];
  return n;
}

double meanAbsDifference(const Image& a, const Image& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(double(a.pixels[i]) - b.pixels[i]);
  return sum / double(a.pixels.size());
}

// Renders twice: no NaN, the same image both times. Returns the first.
RenderOutput renderTwiceAndCheck(const LoadedScene& l, const std::string& label) {
  const RenderOutput a = render(l), b = render(l);
  EXPECT_EQ(a.stats.nanPixels, 0) << label;
  EXPECT_EQ(differingValues(a.radiance, b.radiance), 0) << label << ": not deterministic";
  return a;
}

}  // namespace

TEST(SceneStress, TranslatedByWholeTilesTheImageIsTheSame) {
  // The hero shot (terrain, objects with CSG and fractals, a point light, fog) moved by
  // 1e4 ... 1e7 m in x and z. World texture coordinates and every pattern laid out in
  // world x, z repeat over kMaterialFrameTiles tiles, so a shift by whole periods must
  // leave the image as it was, but for float rounding of camera-relative positions.
  const LoadedScene base = loadSceneAssets(test::sourcePath("scenes/hero.json"),
                                           {"render.width=96", "render.height=54", "render.spp=1"});
  const RenderOutput reference = render(base);
  const double period = ids::kMaterialFrameTiles * base.authored.terrain.textureScaleMetres;
  for (double target : {1e4, 1e5, 1e6, 1e7}) {
    const double shift = std::round(target / period) * period;
    Scene moved = base.authored;
    moved.terrain.centreMetres += glm::dvec2(shift, -shift);
    const glm::dvec3 d(shift, 0.0, -shift);
    moved.camera.position += d;
    moved.camera.lookAt += d;
    for (SdfObjectDesc& o : moved.objects) o.position += d;
    for (LightDesc& li : moved.lights) li.position += d;
    const LoadedScene l = loadSceneAssets(moved);
    const RenderOutput out = renderTwiceAndCheck(l, "shifted " + std::to_string(shift));
    const double mean = meanAbsDifference(reference.radiance, out.radiance);
    std::printf("shift %.0f m: mean |difference| %.2e\n", shift, mean);
    EXPECT_LT(mean, 2e-3) << "shifted by " << shift << " m";
  }
}

TEST(SceneStress, EveryObjectTypeAtTheEndsOfItsSizeRange) {
  // Each type at scale 1e-6 and 1e6 (the ends of objects[].scale), filling the middle of
  // a 40-degree view: the GPU's hits must match the CPU reference (no holes, no false
  // hits), with no NaN, deterministically.
  struct Type {
    std::string name;
    double extent;  // half-width at scale 1, metres
  };
  const std::vector<Type> types = {{"sphere", 1.0},     {"box", 0.5},       {"round_box", 0.5},
                                   {"torus", 1.25},     {"capsule", 2.0},   {"cylinder", 1.0},
                                   {"cone", 1.0},       {"hex_prism", 1.2}, {"menger", 1.0},
                                   {"mandelbulb", 1.2}, {"mandelbox", 6.0}};
  for (const Type& t : types)
    for (double scale : {1e-6, 1e6}) {
      const double y = scale > 1.0 ? 3.0 * t.extent * scale : 10.0, d = 4.0 * t.extent * scale;
      char text[1024];
      std::snprintf(
          text, sizeof text,
          R"({"camera": {"position": [0, %.17g, 0], "look_at": [0, %.17g, %.17g], "fov": 40},
                        "objects": [{"type": "%s", "scale": %.17g, "rotation": [20, 30, 0],
                                     "position": [0, %.17g, %.17g]}],
                        "render": {"width": 48, "height": 27, "spp": 1}})",
          y, y, -d, t.name.c_str(), scale, y, -d);
      const std::string label = t.name + " at scale " + std::to_string(scale);
      const LoadedScene l = loadText(text);
      const RenderOutput out = renderTwiceAndCheck(l, label);
      long covered = 0;
      for (int py = 0; py < out.aux.height; ++py)
        for (int px = 0; px < out.aux.width; ++px)
          covered += out.aux.at(px, py, kAuxObjectT) > 0.0f;
      EXPECT_GT(covered, 30) << label;
      const ObjectAccuracyReport r =
          measureObjectAccuracy(l.scene, l.terrain.heightfield, l.terrain.frame, out.aux);
      EXPECT_EQ(r.holes, 0) << label;
      EXPECT_EQ(r.falseHits, 0) << label;
    }
}

TEST(SceneStress, EveryFractalAtTheEndsOfItsIterations) {
  // 1 and 64 (the ends of objects[].iterations) for each fractal, lit, shadowed and with
  // AO: no NaN, deterministic, and the set still seen.
  for (const char* type : {"menger", "mandelbulb", "mandelbox"})
    for (int iterations : {1, 64}) {
      const double scale = std::string(type) == "mandelbox" ? 0.2 : 1.0;
      char text[1024];
      std::snprintf(text, sizeof text,
                    R"({"camera": {"position": [0, 3, 4.5], "look_at": [0, 2, 0], "fov": 45},
                        "objects": [{"type": "%s", "iterations": %d, "scale": %g, "position": [0, 2, 0]}],
                        "render": {"width": 48, "height": 27, "spp": 1}})",
                    type, iterations, scale);
      const std::string label =
          std::string(type) + " at " + std::to_string(iterations) + " iterations";
      const RenderOutput out = renderTwiceAndCheck(loadText(text), label);
      long covered = 0;
      for (int py = 0; py < out.aux.height; ++py)
        for (int px = 0; px < out.aux.width; ++px)
          covered += out.aux.at(px, py, kAuxObjectT) > 0.0f;
      EXPECT_GT(covered, 20) << label;
    }
}

TEST(SceneStress, OneAndFourThousandSamplesAPixel) {
  // Soft shadows from an object, AO and glass on a 16x9 image: 4096 samples converge
  // without NaN, and the error against them falls with the sample count.
  const std::string text =
      R"({"camera": {"position": [0, 2.5, 6], "look_at": [0, 0.8, 0], "fov": 50},
      "sun": {"direction": [0.5, 0.7, 0.4], "shadow_softness": 3},
      "materials": [{"name": "red", "albedo": [0.8, 0.1, 0.1]}, {"name": "glass", "type": "glass"}],
      "objects": [{"radius": 0.8, "position": [-0.6, 0.8, 0]},
                  {"type": "torus", "radius": 0.7, "material": "glass", "position": [1, 0.5, 0.5]}],
      "render": {"width": 16, "height": 9, "spp": SPP}})";
  auto at = [&](int spp) {
    std::string t = text;
    t.replace(t.find("SPP"), 3, std::to_string(spp));
    return render(loadText(t));
  };
  const RenderOutput converged = at(4096);
  EXPECT_EQ(converged.stats.nanPixels, 0);
  EXPECT_EQ(converged.stats.spp, 4096);
  double last = 1e30;
  for (int spp : {1, 16, 256}) {
    const RenderOutput out = at(spp);
    EXPECT_EQ(out.stats.nanPixels, 0) << spp;
    const double error = meanAbsDifference(out.radiance, converged.radiance);
    std::printf("spp %d: mean |difference| from 4096 spp %.3e\n", spp, error);
    EXPECT_LT(error, last) << spp << " samples";
    last = error;
  }
}

TEST(SceneStress, NoNaNPixelsAtTheEndsOfTheDocumentedRanges) {
  // Fog at the ends of its ranges (a falloff of 1 mm made the density underflow to 0
  // and its integral overflow: 0 * inf), a camera at the centre of spheres 2e4 m and
  // 1e7 m wide (the normal's differences vanish in float there), a smooth union blended
  // over 1e6 m.
  const std::string base = R"("render": {"width": 48, "height": 27, "spp": 1})";
  const std::vector<std::string> scenes = {
      R"({"fog": {"density": 1, "height_falloff": 0.001}, )" + base + "}",
      R"({"fog": {"density": 0.001, "height_falloff": 2}, )" + base + "}",
      R"({"fog": {"density": 1, "height_falloff": 1e7}, )" + base + "}",
      R"({"fog": {"density": 1e-9, "height_falloff": 5}, "camera": {"position": [0, -3000, 0]}, )" +
          base + "}",
      R"({"camera": {"position": [0, 300, 0]}, "objects": [{"radius": 20000, "position": [0, 300, 0]}], )" +
          base + "}",
      R"({"camera": {"position": [0, 300, 0]}, "objects": [{"radius": 1e7, "position": [0, 300, 0]}], )" +
          base + "}",
      R"({"objects": [{"position": [0, 300, -50], "radius": 5},
                      {"type": "box", "op": "smooth_union", "blend": 1e6, "position": [3, 300, -50]}], )" +
          base + "}",
  };
  for (const std::string& text : scenes) {
    const LoadedScene l = loadSceneAssets(parseScene(text, "x.json", "."));
    const RenderOutput out = test::renderWithSky(l.scene, l.terrain, l.sky);
    EXPECT_EQ(out.stats.nanPixels, 0) << text;
  }
}

TEST(SceneStress, EveryNumberAtTheEndsOfDoubleIsRefusedByNameOrRendersWithoutNaN) {
  // Every numeric key that docs/scene-format.md lists (so a key added there is swept
  // too), set to 1e308, -1e308, 1e-308 and 0, whole arrays at once, on a scene with a
  // heightmap, fog, a material, an object and a spot light: either an input error on one
  // line that names the key, or a render without a NaN pixel.
  std::ifstream doc(test::sourcePath("docs/scene-format.md"));
  ASSERT_TRUE(doc);
  const std::regex row(R"(^\| `([a-z_.\[\]]+)` \| (number|integer|\[[^|]*\]) )");
  struct Key {
    std::string path;
    int arity;
  };
  std::vector<Key> keys;
  for (std::string line; std::getline(doc, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    const std::string type = m[2];
    if (type.find("string") != std::string::npos ||
        type.find("integer, integer") != std::string::npos)
      continue;  // sky.faces, terrain.raw_size: not numbers to sweep
    const int commas = int(std::count(type.begin(), type.end(), ','));
    std::string path = m[1];
    for (size_t at; (at = path.find("[]")) != std::string::npos;) path.replace(at, 2, "[0]");
    keys.push_back({path, type[0] == '[' ? commas + 1 : 1});
  }
  ASSERT_GT(keys.size(), 60u) << "the key table's format changed";
  test::TempDir dir;
  Heightfield hf = test::randomHeightfield(33, 33, 5, 3);
  test::writeHeightfieldPng16(dir.file("map.png"), hf);
  const std::string base = R"({"terrain": {"heightmap": ")" + dir.file("map.png") +
                           R"(", "size": [400, 400], "height_range": [0, 60]},
      "camera": {"position": [0, 120, 300], "look_at": [0, 20, 0]},
      "fog": {"density": 0.0001},
      "materials": [{"name": "m", "albedo": [0.5, 0.5, 0.5]}],
      "objects": [{"type": "sphere", "radius": 20, "position": [0, 60, 0]}],
      "lights": [{"type": "spot", "position": [0, 150, 60], "direction": [0, -1, 0], "range": 500, "intensity": 1e5}],
      "render": {"width": 8, "height": 8, "spp": 1}})";
  int refused = 0, rendered = 0;
  for (const Key& k : keys)
    for (const char* v : {"1e308", "-1e308", "1e-308", "0"}) {
      std::string value = v;
      if (k.arity > 1) {
        value = "[" + value;
        for (int i = 1; i < k.arity; ++i) value += std::string(",") + v;
        value += "]";
      }
      const std::string set = k.path + "=" + value;
      try {
        const LoadedScene l =
            loadSceneAssets(parseScene(base, "sweep.json", dir.path().string(), {set}));
        const RenderOutput out = render(l);
        EXPECT_EQ(out.stats.nanPixels, 0) << "--set " << set;
        ++rendered;
      } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(k.path), std::string::npos) << "--set " << set << ": " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        ++refused;
      }
    }
  std::printf("%zu keys: %d values refused by name, %d rendered without NaN\n", keys.size(),
              refused, rendered);
}
