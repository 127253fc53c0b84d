#include "cli/commands.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/input_file.h"
#include "core/memory.h"
#include "core/progress.h"
#include "core/tonemap.h"
#include "gl/context.h"
#include "gl/shader_source.h"
#include "render/accuracy.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/session.h"
#include "scene/enums.h"
#include "scene/json_reader.h"
#include "scene/scene.h"
#include "scene/shot_list.h"
#include "sky/cubemap.h"
#include "terrain/cone_map.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace terra::cli {

namespace {

constexpr const char* kUsage =
    R"(terramarch: heightmap terrain by cone stepping, rendered with OpenGL 4.5

usage:
  terramarch render SCENE.json -o OUT.png|OUT.exr [options]
  terramarch render --shots SHOTS.json [--shard I/N] [--list] [-o PATTERN] [options]
                                              render a shot list, or the I-th of N shares
                                              of it; complete shots are skipped
                                              (docs/batch.md)
  terramarch accuracy SCENE.json --json OUT.json [--image ERR.png] [--method M] [--steps N]
                                              compare the GPU march with the exact CPU
                                              reference at every primary ray
  terramarch bake SCENE.json|HEIGHTMAP        bake (and cache) the cone map ahead of time
  terramarch convert SCENE.json|HEIGHTMAP -o OUT.png|OUT.r16|OUT.exr|OUT.r32
                    [--crop X,Z,W,H] [--resize W,H] [--heights LO,HI]
                                              write the terrain as a heightmap that engines
                                              and this renderer read (16-bit over its height
                                              range, or float metres), and print the scene
                                              keys that place it as the input was placed;
                                              --crop takes W x H samples from sample X, Z,
                                              --resize resamples the surface to W x H samples
                                              over the same extent, --heights maps the
                                              heights onto LO ... HI metres
  terramarch sky SCENE.json|SKY -o FOLDER|OUT.exr|OUT.png [--layout L] [--format exr|png]
                                              write a scene's sky, or convert a sky (a folder
                                              of faces or one image), as six cube faces
                                              (--layout faces, the default), a 4:3 cross, a
                                              6:1 strip or a 2:1 equirectangular panorama
                                              (cross, strip, equirect)
  terramarch --help | --version

render options:
  -o, --output FILE      PNG (8-bit sRGB, tone mapped) or EXR (linear float)
  --width W --height H   image size in pixels (render.width, render.height)
  --spp N                samples per pixel (render.spp)
  --method M             auto | cone | maxmip | relaxed | relaxed_binary | pom | linear
                         (render.method)
  --steps N              march iteration budget (render.steps; 0 = method default)
  --set key.path=value   override any scene key; repeatable; same checks as the file
  --stats FILE.json      write timings, step counts and the feature set
  --backend B            osmesa (default) | egl
  --half                 write EXR as half floats
  --aov LIST             EXR channels beside the colour, comma-separated: z (Z, metres
                         along the ray), n (N.x N.y N.z), p (P.x P.y P.z, metres from the
                         camera), steps (and OUT.steps.png, a heat map), id (objectId,
                         materialId; -1 terrain, -2 sky, -3 tree), albedo (albedo.R .G .B),
                         samples (the samples each pixel took)
  --quiet                no progress bar, no summary line
  --shots FILE.json      a shot list: scenes, overrides and an output pattern
                         ({shot}, {index}, {index:04d}, {frame:04d})
  --shard I/N            only the I-th (from 0) of N equal, contiguous shares
  --list                 print the shard's plan (index, name, output, done or todo)

exit status: 0 ok, 1 internal failure (no GL context, shader error), 2 bad input
)";

struct UsageError : InputError {
  using InputError::InputError;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  SceneOverrides sets;
  bool quiet = false, half = false, list = false;
};

// Options that take a value, and what --set they stand for (if any).
const std::map<std::string, std::string> kValueOptions = {
    {"-o", ""},
    {"--output", ""},
    {"--stats", ""},
    {"--backend", ""},
    {"--json", ""},
    {"--format", ""},
    {"--image", ""},
    {"--set", ""},
    {"--shots", ""},
    {"--shard", ""},
    {"--layout", ""},
    {"--crop", ""},
    {"--resize", ""},
    {"--heights", ""},
    {"--width", "render.width"},
    {"--height", "render.height"},
    {"--spp", "render.spp"},
    {"--method", "render.method"},
    {"--steps", "render.steps"},
};

Args parseArgs(const std::vector<std::string>& args, size_t first) {
  Args a;
  for (size_t i = first; i < args.size(); ++i) {
    std::string arg = args[i];
    std::string value;
    bool hasInline = false;
    if (arg.rfind("--", 0) == 0) {
      if (size_t eq = arg.find('='); eq != std::string::npos && arg.substr(0, eq) != "--set") {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        hasInline = true;
      }
    }
    if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--half") {
      a.half = true;
    } else if (arg == "--list") {
      a.list = true;
    } else if (arg == "--aov") {
      if (!hasInline) {
        if (i + 1 >= args.size())
          throw UsageError(arg, "option needs a value (see terramarch --help)");
        value = args[++i];
      }
      // "z,n,steps" -> render.aovs=["z","n","steps"], blamed on the --aov.
      std::string list = "[";
      size_t start = 0;
      while (start <= value.size()) {
        const size_t comma = std::min(value.find(',', start), value.size());
        list += (list.size() > 1 ? ",\"" : "\"") + value.substr(start, comma - start) + "\"";
        start = comma + 1;
      }
      a.sets.push_back(SceneOverride("render.aovs=" + list + "]", "--aov " + value));
    } else if (auto it = kValueOptions.find(arg); it != kValueOptions.end()) {
      if (!hasInline) {
        if (i + 1 >= args.size())
          throw UsageError(arg, "option needs a value (see terramarch --help)");
        value = args[++i];
      }
      if (arg == "--set") {
        a.sets.push_back(value);
      } else if (!it->second.empty()) {
        a.sets.push_back(SceneOverride(it->second + "=" + value, arg));
      } else {
        a.options[arg == "--output" ? "-o" : arg] = value;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError(arg, "unknown option (see terramarch --help)");
    } else {
      a.positional.push_back(arg);
    }
  }
  return a;
}

std::string opt(const Args& a, const std::string& key, const std::string& def = "") {
  auto it = a.options.find(key);
  return it == a.options.end() ? def : it->second;
}

GLBackend backendFrom(const Args& a) {
  GLBackend b = GLBackend::OSMesa;
  std::string name = opt(a, "--backend", "osmesa");
  if (!parseBackend(name, b))
    throw UsageError("--backend " + name, "unknown backend, expected osmesa or egl");
  return b;
}

void writeJson(const std::string& path, const json& j) {
  writeFileAtomically(path, j.dump(2) + "\n");
}

json statsJson(const RenderStats& s, const TerrainAsset& t, double wallMs, const Scene& scene) {
  return json{{"scene", scene.name},
              {"width", s.width},
              {"height", s.height},
              {"spp", s.spp},
              {"backend", s.backend},
              {"gl_platform", s.glPlatform},
              {"gl_renderer", s.glRenderer},
              {"method", s.method},
              {"steps", s.steps},
              {"frame_ms", s.frameMs},
              {"frame_ms_source", "glFinish-bracketed steady clock over all passes"},
              {"gpu_query_ms", s.gpuQueryMs},
              {"wall_ms", wallMs},
              {"compile_ms", s.compileMs},
              {"warmup_ms", s.warmupMs},
              {"upload_ms", s.uploadMs},
              {"sun_shadow_map_ms", s.sunShadowMs},
              {"cloud_shadow_map_ms", s.cloudShadowMs},
              {"scatter_table_ms", s.scatterTableMs},
              {"cone_bake_ms", t.coneBakeMs},
              {"cone_from_cache", t.coneFromCache},
              {"shader_dir", shaderRoot()},
              {"relaxed_bake_ms", t.relaxedBakeMs},
              {"relaxed_from_cache", t.relaxedFromCache},
              {"maxmip_build_ms", t.maxMipBuildMs},
              {"steps_mean", s.stepsMean},
              {"steps_mean_in_box", s.stepsMeanInBox},
              {"steps_max", s.stepsMax},
              {"budget_exhausted", s.budgetExhausted},
              {"terrain_pixels", s.terrainPixels},
              {"nan_pixels", s.nanPixels},
              {"noise_threshold", scene.render.noiseThreshold},
              {"aa_contrast", scene.render.aaContrast},
              {"samples_taken", s.samplesTaken},
              {"samples_per_pixel_mean", s.samplesPerPixelMean},
              {"samples_per_pixel_min", s.samplesPerPixelMin},
              {"samples_per_pixel_max", s.samplesPerPixelMax},
              {"resident_mib", residentMebibytes()},
              {"heightmap", t.heightfield.source},
              {"heightmap_size", {t.heightfield.width, t.heightfield.height}},
              {"heightmap_downsampled_from", {t.downsampledFrom.x, t.downsampledFrom.y}},
              {"heightmap_no_data_filled", t.heightfield.noDataFilled},
              {"defines", s.defines}};
}

ImageMetadata exrMetadata(const Scene& scene) {
  ImageMetadata meta;
  meta.strings.push_back({"terramarch:scene", scene.name});
  meta.strings.push_back({"terramarch:scene_file", scene.file});
  meta.strings.push_back({"terramarch:method", methodName(scene.render.method)});
  const CameraDesc& c = scene.camera;
  meta.floats.push_back({"terramarch:camera_position",
                         {float(c.position.x), float(c.position.y), float(c.position.z)}});
  const CameraBasis basis = makeCamera(c);
  meta.floats.push_back({"terramarch:camera_forward",
                         {float(basis.forward.x), float(basis.forward.y), float(basis.forward.z)}});
  meta.floats.push_back({"terramarch:camera_fov_y_deg", {float(c.fovYDeg)}});
  meta.hasWorldToCamera = true;
  // OpenEXR's M44f is row-vector convention (p' = p M): the transpose of glm's column form.
  const glm::dmat4 m = basis.cameraFromWorld();
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) meta.worldToCamera[size_t(r * 4 + col)] = float(m[r][col]);
  return meta;
}

// OUT.exr's steps heat map: OUT.steps.png.
std::string stepsHeatMapPath(const std::string& out) {
  return fs::path(out).replace_extension(".steps.png").string();
}

// AOVs are EXR channels: an image that cannot hold them, or a heat map that cannot be
// written, is refused before anything renders.
void checkAovOutputs(const Scene& scene, const std::string& out) {
  if (!scene.render.aovs) return;
  if (imageExtension(out) != "exr")
    throw InputError(
        scene.keyLocation("render.aovs"),
        "AOVs are EXR channels: the output " + shortenForMessage(out) + " must end in .exr");
  if (scene.render.aovs & aovBit(Aov::Steps)) checkOutputPath(stepsHeatMapPath(out));
}

// The colour and the scene's AOVs as channels of one EXR, named as compositors read them.
// A ray that hits nothing has Z = +inf and N, P, albedo 0.
void writeAovExr(const std::string& out, const RenderOutput& r, const Scene& scene,
                 ExrPixelType type) {
  const AovMask m = scene.render.aovs;
  std::vector<std::string> names = {"R", "G", "B"};
  if (m & aovBit(Aov::Z)) names.push_back("Z");
  if (m & aovBit(Aov::N)) names.insert(names.end(), {"N.x", "N.y", "N.z"});
  if (m & aovBit(Aov::P)) names.insert(names.end(), {"P.x", "P.y", "P.z"});
  if (m & aovBit(Aov::Steps)) names.push_back("steps");
  if (m & aovBit(Aov::Id)) names.insert(names.end(), {"objectId", "materialId"});
  if (m & aovBit(Aov::Albedo)) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
  if (m & aovBit(Aov::Samples)) names.push_back("samples");
  const int W = r.radiance.width, H = r.radiance.height;
  Image img = makeImage(W, H, int(names.size()));
  const CameraBasis cam = makeCamera(scene.camera);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      std::vector<float> px;
      for (int c = 0; c < 3; ++c) px.push_back(r.radiance.at(x, y, c));
      const float objectT = r.aux.at(x, y, kAuxObjectT), terrainT = r.aux.at(x, y, kAuxTerrainT);
      const bool hit = objectT >= 0.0f || terrainT >= 0.0f;
      const float z = objectT >= 0.0f ? objectT : terrainT >= 0.0f ? terrainT : INFINITY;
      if (m & aovBit(Aov::Z)) px.push_back(z);
      if (m & aovBit(Aov::N))
        for (int c = 0; c < 3; ++c) px.push_back(r.aovNormal.at(x, y, c));
      if (m & aovBit(Aov::P)) {
        const glm::dvec3 p =
            hit ? primaryRayDirection(cam, x, y, W, H) * double(z) : glm::dvec3(0.0);
        px.insert(px.end(), {float(p.x), float(p.y), float(p.z)});
      }
      if (m & aovBit(Aov::Steps)) px.push_back(r.aux.at(x, y, kAuxSteps));
      if (m & aovBit(Aov::Id))
        px.insert(px.end(), {r.aovNormal.at(x, y, 3), r.aovAlbedo.at(x, y, 3)});
      if (m & aovBit(Aov::Albedo))
        for (int c = 0; c < 3; ++c) px.push_back(r.aovAlbedo.at(x, y, c));
      if (m & aovBit(Aov::Samples)) px.push_back(r.samples.at(x, y, 0));
      for (size_t c = 0; c < px.size(); ++c) img.at(x, y, int(c)) = px[c];
    }
  ImageMetadata meta = exrMetadata(scene);
  // P is relative to the camera, whose position float cannot hold far from the origin:
  // in full here, and as float in terramarch:camera_position.
  char position[96];
  std::snprintf(position, sizeof position, "%.17g %.17g %.17g", scene.camera.position.x,
                scene.camera.position.y, scene.camera.position.z);
  meta.strings.push_back({"terramarch:camera_position_exact", position});
  meta.strings.push_back(
      {"terramarch:P", "metres from terramarch:camera_position_exact, world axes"});
  writeExr(out, img, meta, type, names);
  if (m & aovBit(Aov::Steps)) {
    // A heat map for eyes: black (0) through red and yellow to white (the most steps).
    float most = 1.0f;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) most = std::max(most, r.aux.at(x, y, kAuxSteps));
    Image heat = makeImage(W, H, 3);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const float t = r.aux.at(x, y, kAuxSteps) / most;
        heat.at(x, y, 0) = std::clamp(3.0f * t, 0.0f, 1.0f);
        heat.at(x, y, 1) = std::clamp(3.0f * t - 1.0f, 0.0f, 1.0f);
        heat.at(x, y, 2) = std::clamp(3.0f * t - 2.0f, 0.0f, 1.0f);
      }
    writePng8(stepsHeatMapPath(out), heat);
  }
}

// Renders one loaded scene and writes its image and (if statsPath) stats: the image
// first, the stats last, each atomically, so that a shot with both is complete.
void renderAndWrite(Session& session, const std::string& out, const std::string& statsPath,
                    const Args& a, std::chrono::steady_clock::time_point wall0) {
  const Scene& scene = session.scene();
  const SkyAsset& sky = session.sky();
  const TerrainAsset& terrain = session.terrain();
  std::optional<ProgressBar> bar;
  RenderOutput result = session.renderer().render(scene, [&](int, int total) {
    if (!bar) bar.emplace("rendering", total, !a.quiet);
    bar->advance();
  });
  if (bar) bar->finish();
  // render.auto_exposure: the stops that bring the image to middle grey (PNG output; an
  // EXR stays linear and unscaled). Reported in the stats either way.
  const double autoStops = scene.render.autoExposure ? autoExposureStops(result.radiance) : 0.0;
  if (imageExtension(out) == "png") {
    Image display =
        toDisplay(result.radiance, float(scene.render.exposure + autoStops), scene.render.toneMap);
    writePng8(out, display);
  } else if (scene.render.aovs) {
    writeAovExr(out, result, scene, a.half ? ExrPixelType::Half : ExrPixelType::Float);
  } else {
    writeExr(out, result.radiance, exrMetadata(scene),
             a.half ? ExrPixelType::Half : ExrPixelType::Float);
  }
  const double wallMs = msSince(wall0);
  if (!statsPath.empty()) {
    json stats = statsJson(result.stats, terrain, wallMs, scene);
    stats["sky"] = sky.source;
    stats["sky_face_size"] = sky.cube.size;
    stats["sky_load_ms"] = sky.loadMs;
    stats["sky_prefilter_ms"] = result.stats.skyPrefilterMs;
    stats["sky_prefilter_from_cache"] = result.stats.skyPrefilterFromCache;
    stats["sun_direction"] = {scene.sun.direction.x, scene.sun.direction.y, scene.sun.direction.z};
    stats["sun_intensity"] = scene.sun.intensity;
    stats["sun_colour"] = {scene.sun.colour.x, scene.sun.colour.y, scene.sun.colour.z};
    stats["sun_measured_in_sky"] = sky.foundSun ? json(sky.foundSun->measured) : json(nullptr);
    stats["auto_exposure_stops"] = autoStops;
    writeJson(statsPath, stats);
  }
  if (!a.quiet) {
    // Adaptive sampling says how many samples it took of the budget.
    char taken[64] = "";
    if (scene.render.noiseThreshold > 0.0 || scene.render.aaContrast > 0.0)
      std::snprintf(taken, sizeof taken, " (adaptive: %.1f taken)",
                    result.stats.samplesPerPixelMean);
    std::printf("terramarch: wrote %s (%dx%d, %d spp%s, %s, frame %.0f ms, wall %.0f ms)\n",
                out.c_str(), result.stats.width, result.stats.height, result.stats.spp, taken,
                result.stats.method.c_str(), result.stats.frameMs, wallMs);
  }
}

// A shot list, or one shard of it, in one process and one GL context. Every shot's
// scene is read and checked, and every output path checked, before the first renders.
int cmdRenderShots(const Args& a) {
  if (!a.positional.empty())
    throw UsageError("render --shots", "takes no scene file: the shot list names the scenes");
  const ShotList list = loadShotList(opt(a, "--shots"), opt(a, "-o"));
  const Shard shard = a.options.count("--shard") ? parseShard(opt(a, "--shard")) : Shard{};
  const std::vector<Shot> shots = shardShots(list, shard);
  if (a.list) {
    for (const Shot& s : shots)
      std::printf("%d\t%s\t%s\t%s\n", s.index, s.name.c_str(), s.outputPath.c_str(),
                  shotIsComplete(s) ? "done" : "todo");
    return kExitOk;
  }
  std::vector<std::pair<Shot, SceneOverrides>> todo;
  for (const Shot& s : shots) {
    if (shotIsComplete(s)) {
      if (!a.quiet) std::printf("terramarch: %s: complete, skipped\n", s.name.c_str());
      continue;
    }
    SceneOverrides sets = s.sets;
    for (const auto& o : a.sets) sets.push_back(o);
    // Every scene's errors before anything is written.
    checkAovOutputs(loadScene(s.scenePath, sets), s.outputPath);
    todo.emplace_back(s, std::move(sets));
  }
  // The pattern's folders are made (a cluster's output tree need not exist), then every
  // output is checked.
  for (const auto& [shot, sets] : todo) {
    const fs::path folder = fs::path(shot.outputPath).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::exists(folder, ec)) fs::create_directories(folder, ec);
    checkOutputPath(shot.outputPath);
    checkOutputPath(shot.statsPath);
  }
  if (todo.empty()) return kExitOk;
  auto context = createHeadlessContext(backendFrom(a));
  for (const auto& [shot, sets] : todo) {
    const auto wall0 = std::chrono::steady_clock::now();
    Session session(loadSceneAssets(shot.scenePath, sets), *context);
    renderAndWrite(session, shot.outputPath, shot.statsPath, a, wall0);
  }
  return kExitOk;
}

int cmdRender(const Args& a) {
  auto wall0 = std::chrono::steady_clock::now();
  if (a.options.count("--shots")) return cmdRenderShots(a);
  if (a.options.count("--shard"))
    throw UsageError("--shard", "shards a shot list: give --shots too");
  if (a.list) throw UsageError("--list", "lists a shot list: give --shots too");
  if (a.positional.size() != 1)
    throw UsageError("render", "expected one scene file (see terramarch --help)");
  const std::string out = opt(a, "-o");
  if (out.empty()) throw UsageError("render", "missing -o OUT.png|OUT.exr");
  const std::string ext = imageExtension(out);
  if (ext != "png" && ext != "exr") throw UsageError(out, "output must end in .png or .exr");
  const std::string statsPath = opt(a, "--stats");
  const GLBackend backend = backendFrom(a);
  // Every output can be written, or nothing is rendered (and nothing is replaced).
  checkOutputPath(out);
  if (!statsPath.empty()) checkOutputPath(statsPath);
  Session session(a.positional[0], a.sets, backend);
  checkAovOutputs(session.scene(), out);
  renderAndWrite(session, out, statsPath, a, wall0);
  return kExitOk;
}

json accuracyJson(const AccuracyReport& r, const RenderStats& st, const Scene& scene,
                  const TerrainAsset& t) {
  return json{{"scene", scene.name},
              {"method", st.method},
              {"steps", st.steps},
              {"width", st.width},
              {"height", st.height},
              {"heightmap", t.heightfield.source},
              {"cell_metres", std::min(t.frame.cellMetres.x, t.frame.cellMetres.y)},
              {"pixels", r.pixels},
              {"reference_hits", r.referenceHits},
              {"gpu_hits", r.gpuHits},
              {"holes", r.holes},
              {"false_hits", r.falseHits},
              {"grazing_ambiguous", r.grazing},
              {"depth_error_max_texels", r.depthErrorMaxTexels},
              {"depth_error_mean_texels", r.depthErrorMeanTexels},
              {"depth_error_max_relative", r.depthErrorMaxRelative},
              {"depth_error_mean_relative", r.depthErrorMeanRelative},
              {"depth_error_max_metres", r.depthErrorMaxMetres},
              {"depth_error_mean_metres", r.depthErrorMeanMetres},
              {"frame_ms", st.frameMs},
              {"steps_mean", st.stepsMean},
              {"steps_max", st.stepsMax},
              {"budget_exhausted", st.budgetExhausted},
              {"nan_pixels", st.nanPixels}};
}

int cmdAccuracy(const Args& a) {
  if (a.positional.size() != 1)
    throw UsageError("accuracy", "expected one scene file (see terramarch --help)");
  const std::string jsonPath = opt(a, "--json");
  const std::string imagePath = opt(a, "--image");
  if (jsonPath.empty()) throw UsageError("accuracy", "missing --json OUT.json");
  if (!imagePath.empty() && imageExtension(imagePath) != "png")
    throw UsageError(imagePath, "error image must end in .png");
  const GLBackend backend = backendFrom(a);
  checkOutputPath(jsonPath);
  if (!imagePath.empty()) checkOutputPath(imagePath);
  // Only the centre ray of each pixel is compared: one sample is enough.
  SceneOverrides sets = a.sets;
  sets.push_back("render.spp=1");
  Session session(a.positional[0], sets, backend);
  const Scene& scene = session.scene();
  const TerrainAsset& terrain = session.terrain();
  RenderOutput result = session.renderer().render(scene);
  Image errorImage;
  AccuracyReport report = measureAccuracy(scene, terrain.heightfield, terrain.frame, result.aux,
                                          imagePath.empty() ? nullptr : &errorImage);
  json out = accuracyJson(report, result.stats, scene, terrain);
  ObjectAccuracyReport objects;
  if (!scene.objects.empty()) {
    Image objectErrors;
    objects = measureObjectAccuracy(scene, terrain.heightfield, terrain.frame, result.aux,
                                    imagePath.empty() ? nullptr : &objectErrors);
    // One error image: the objects' classification over the terrain's where they hit.
    if (!imagePath.empty())
      for (size_t i = 0; i < objectErrors.pixels.size(); i += 3)
        if (result.aux.pixels[i / 3 * 4 + 3] >= 0.0f || objectErrors.pixels[i] > 0.0f)
          for (size_t c = 0; c < 3; ++c) errorImage.pixels[i + c] = objectErrors.pixels[i + c];
    out["objects"] = {{"pixels", objects.pixels},
                      {"reference_hits", objects.referenceHits},
                      {"gpu_hits", objects.gpuHits},
                      {"holes", objects.holes},
                      {"false_hits", objects.falseHits},
                      {"grazing_ambiguous", objects.grazing},
                      {"depth_error_max_metres", objects.depthErrorMaxMetres},
                      {"depth_error_mean_metres", objects.depthErrorMeanMetres},
                      {"depth_error_max_pixels", objects.depthErrorMaxPixels},
                      {"depth_error_mean_pixels", objects.depthErrorMeanPixels},
                      {"reference_step", "1/8 pixel footprint"},
                      {"reference_ms", objects.referenceMs}};
  }
  if (!imagePath.empty()) writePng8(imagePath, errorImage);
  writeJson(jsonPath, out);
  if (!a.quiet)
    std::printf(
        "terramarch: %s %s/%d: %ld holes, %ld false hits, depth error max %.4g texel (mean %.3g), "
        "%.1f steps/ray, %.0f ms -> %s\n",
        scene.name.c_str(), result.stats.method.c_str(), result.stats.steps, report.holes,
        report.falseHits, report.depthErrorMaxTexels, report.depthErrorMeanTexels,
        result.stats.stepsMean, result.stats.frameMs, jsonPath.c_str());
  if (!a.quiet && !scene.objects.empty())
    std::printf(
        "terramarch: %s objects: %ld holes, %ld false hits, %ld grazing of %ld hits, depth "
        "error max %.3g px (mean %.2g)\n",
        scene.name.c_str(), objects.holes, objects.falseHits, objects.grazing,
        objects.referenceHits, objects.depthErrorMaxPixels, objects.depthErrorMeanPixels);
  return kExitOk;
}

// Writes a scene's sky (procedural, gradient or a converted image), or any sky file or
// folder, in one of the layouts loadCubemap reads back.
int cmdSky(const Args& a) {
  if (a.positional.size() != 1)
    throw UsageError("sky",
                     "expected one scene file, sky image or sky folder (see terramarch --help)");
  const std::string out = opt(a, "-o");
  if (out.empty()) throw UsageError("sky", "missing -o FOLDER|OUT.exr|OUT.png");
  const std::string layout = opt(a, "--layout", "faces");
  if (layout != "faces" && layout != "cross" && layout != "strip" && layout != "equirect")
    throw UsageError("--layout " + layout, "expected faces, cross, strip or equirect");
  const std::string format = opt(a, "--format", "exr");
  if (format != "exr" && format != "png")
    throw UsageError("--format " + format, "expected exr or png");
  if (layout != "faces") {
    const std::string ext = imageExtension(out);
    if (ext != "exr" && ext != "png")
      throw UsageError(out, "a " + layout + " is one image: the output must end in .exr or .png");
    checkOutputPath(out);
  }
  const std::string& in = a.positional[0];
  Cubemap cube;
  std::string source;
  if (imageExtension(in) == "json") {
    Scene scene = loadScene(in, a.sets);
    SkyAsset sky = loadSkyAsset(scene);
    cube = std::move(sky.cube);
    source = sky.source;
  } else {
    cube = loadCubemap(in, kMaxSkyFaceSize);
    source = in;
  }
  if (layout == "faces") {
    writeCubemapFaces(cube, out, format);
  } else {
    writeSkyImage(layout == "cross"   ? cubemapToCross(cube)
                  : layout == "strip" ? cubemapToStrip(cube)
                                      : cubemapToEquirect(cube, 4 * cube.size),
                  out);
  }
  if (!a.quiet)
    std::printf("terramarch: wrote the %s sky (%d px faces) to %s%s\n", source.c_str(), cube.size,
                out.c_str(),
                layout == "faces" ? ("/{px,nx,py,ny,pz,nz}." + format).c_str()
                                  : (layout == "cross"   ? " as a 4:3 cross"
                                     : layout == "strip" ? " as a 6:1 strip"
                                                         : " as a 2:1 panorama"));
  return kExitOk;
}

int cmdBake(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("bake", "expected one scene file or heightmap");
  const std::string& in = a.positional[0];
  Heightfield hf;
  ConeKind kind = ConeKind::Conservative;
  if (imageExtension(in) == "json") {
    Scene scene = loadScene(in, a.sets);
    if (scene.render.method == MarchMethod::Relaxed ||
        scene.render.method == MarchMethod::RelaxedBinary)
      kind = ConeKind::Relaxed;
    if (scene.terrain.heightmap.empty())
      throw InputError(in, "terrain.heightmap: the scene names no heightmap");
    hf = loadHeightfield(scene.terrain.heightmap, scene.terrain.raw);
  } else {
    hf = loadHeightfield(in);
  }
  ConeMapLoad load = loadOrBakeConeMap(hf, kind);
  if (!a.quiet)
    std::printf("terramarch: %s for %s (%dx%d cells) %s %s\n",
                kind == ConeKind::Relaxed ? "relaxed cone map" : "cone map", hf.source.c_str(),
                load.map.width, load.map.height, load.fromCache ? "found in cache" : "baked in",
                load.fromCache
                    ? load.cachePath.c_str()
                    : (std::to_string(load.bakeSeconds) + " s -> " + load.cachePath).c_str());
  return kExitOk;
}

// An option's comma-separated numbers ("--crop 0,0,64,64"), exactly count of them.
std::vector<double> numbersOf(const Args& a, const std::string& option, size_t count) {
  const std::string text = opt(a, option);
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError(option + " " + text, "'" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != count)
    throw UsageError(option + " " + text,
                     "expected " + std::to_string(count) + " comma-separated numbers");
  return v;
}

// The terrain of a scene (or a heightmap, placed by the defaults or its georeferencing)
// as another heightmap: 16-bit formats hold the heights normalised over their range,
// float formats the heights in metres. The scene keys that place the output as the
// input was placed go to stdout, with the quantisation error of 16 bits.
int cmdConvert(const Args& a) {
  if (a.positional.size() != 1)
    throw UsageError("convert", "expected one scene file or heightmap (see terramarch --help)");
  const std::string out = opt(a, "-o");
  if (out.empty()) throw UsageError("convert", "missing -o OUT.png|OUT.r16|OUT.exr|OUT.r32");
  const std::string ext = imageExtension(out);
  const bool sixteen = ext == "png" || ext == "r16";
  if (!sixteen && ext != "exr" && ext != "r32")
    throw InputError(out, "unknown heightmap format '" + ext + "', expected png, r16, exr or r32");
  checkOutputPath(out);
  const std::string& in = a.positional[0];
  Scene scene = imageExtension(in) == "json" ? loadScene(in, a.sets) : Scene();
  if (imageExtension(in) != "json") scene.terrain.heightmap = in;
  if (scene.terrain.heightmap.empty())
    throw InputError(in, "terrain.heightmap: the scene names no heightmap");
  Heightfield hf = loadHeightfield(scene.terrain.heightmap, scene.terrain.raw);
  const TerrainFrame frame = TerrainFrame::from(scene.terrain, hf);
  glm::dvec2 minCorner = frame.minCorner, cell = frame.cellMetres;
  if (a.options.count("--crop")) {
    const std::vector<double> c = numbersOf(a, "--crop", 4);
    const int x0 = int(c[0]), z0 = int(c[1]), w = int(c[2]), h = int(c[3]);
    if (x0 < 0 || z0 < 0 || w < 2 || h < 2 || x0 + w > hf.width || z0 + h > hf.height)
      throw UsageError("--crop " + opt(a, "--crop"),
                       "expected X,Z,W,H with W, H >= 2 inside the map's " +
                           std::to_string(hf.width) + "x" + std::to_string(hf.height) + " samples");
    hf = cropHeightfield(hf, x0, z0, w, h);
    minCorner += cell * glm::dvec2(x0, z0);
  }
  if (a.options.count("--resize")) {
    const std::vector<double> r = numbersOf(a, "--resize", 2);
    if (r[0] < 2 || r[1] < 2 || r[0] > kMaxHeightmapSamples || r[1] > kMaxHeightmapSamples)
      throw UsageError(
          "--resize " + opt(a, "--resize"),
          "expected W,H of 2 ... " + std::to_string(kMaxHeightmapSamples) + " samples");
    const glm::dvec2 cells(hf.width - 1, hf.height - 1);
    hf = resampleHeightfield(hf, int(r[0]), int(r[1]));
    cell *= cells / glm::dvec2(hf.width - 1, hf.height - 1);
  }
  // The map's heights span [srcLo, srcHi]; the output's [lo, hi], which --heights sets
  // (a flat map goes to its low end).
  double srcLo = 1e300, srcHi = -1e300;
  for (float v : hf.values)
    srcLo = std::min(srcLo, frame.worldHeight(v)), srcHi = std::max(srcHi, frame.worldHeight(v));
  double lo = srcLo, hi = srcHi;
  if (a.options.count("--heights")) {
    const std::vector<double> r = numbersOf(a, "--heights", 2);
    if (!(r[0] < r[1]) || std::abs(r[0]) > 1e6 || std::abs(r[1]) > 1e6)
      throw UsageError("--heights " + opt(a, "--heights"),
                       "expected LO,HI metres with LO < HI, each within 1e6");
    lo = r[0];
    hi = srcHi > srcLo ? r[1] : r[0];
  }
  const double span = hi - lo;
  auto metres = [&](float v) {
    return srcHi > srcLo ? lo + (frame.worldHeight(v) - srcLo) * span / (srcHi - srcLo) : lo;
  };
  auto normalised = [&](float v) { return span > 0.0 ? (metres(v) - lo) / span : 0.0; };
  const size_t n = hf.values.size();
  if (ext == "png" || ext == "exr") {
    Image img = makeImage(hf.width, hf.height, 1);
    for (size_t i = 0; i < n; ++i)
      img.pixels[i] = ext == "png" ? float(normalised(hf.values[i])) : float(metres(hf.values[i]));
    if (ext == "png")
      writePng16(out, img);
    else
      writeExr(out, img, {}, ExrPixelType::Float);
  } else {
    // Raw, little-endian, rows of samples with no header (what engines export).
    std::string bytes(n * (sixteen ? 2 : 4), '\0');
    for (size_t i = 0; i < n; ++i) {
      if (sixteen) {
        const auto q = uint16_t(std::lround(normalised(hf.values[i]) * 65535.0));
        bytes[2 * i] = char(q & 0xff);
        bytes[2 * i + 1] = char(q >> 8);
      } else {
        const float y = float(metres(hf.values[i]));
        uint32_t u;
        std::memcpy(&u, &y, 4);
        for (int k = 0; k < 4; ++k) bytes[4 * i + size_t(k)] = char((u >> (8 * k)) & 0xff);
      }
    }
    writeFileAtomically(out, bytes);
  }
  const glm::dvec2 size = cell * glm::dvec2(hf.width - 1, hf.height - 1);
  const glm::dvec2 centre = minCorner + 0.5 * size;
  json terrain = {{"heightmap", fs::absolute(out).string()},
                  {"size", {size.x, size.y}},
                  {"centre", {centre.x, centre.y}},
                  {"height_range", sixteen ? json{lo, hi} : json{0.0, 1.0}}};
  if (ext == "r16" || ext == "r32") terrain["raw_size"] = {hf.width, hf.height};
  std::printf("%s\n", json{{"terrain", terrain}}.dump().c_str());
  if (!a.quiet)
    std::fprintf(stderr, "terramarch: %s: %dx%d samples, heights %.6g ... %.6g m%s\n", out.c_str(),
                 hf.width, hf.height, lo, hi,
                 sixteen
                     ? (", 16 bits: within " + formatNumber(0.5 * span / 65535.0) + " m").c_str()
                     : ", float metres: exact");
  return kExitOk;
}

}  // namespace

int run(const std::vector<std::string>& args) {
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::fputs(kUsage, args.empty() ? stderr : stdout);
      return args.empty() ? kExitInput : kExitOk;
    }
    if (args[0] == "--version") {
      std::printf("terramarch %s\n", TERRAMARCH_VERSION);
      return kExitOk;
    }
    const std::string& cmd = args[0];
    Args a = parseArgs(args, 1);
    if (cmd == "render") return cmdRender(a);
    if (cmd == "bake") return cmdBake(a);
    if (cmd == "accuracy") return cmdAccuracy(a);
    if (cmd == "sky") return cmdSky(a);
    if (cmd == "convert") return cmdConvert(a);
    throw UsageError(cmd, "unknown command (see terramarch --help)");
  } catch (const InputError& e) {
    std::fprintf(stderr, "terramarch: %s\n", e.what());
    return kExitInput;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "terramarch: %s\n", e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terramarch: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

}  // namespace terra::cli
