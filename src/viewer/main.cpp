// terramarch-view: the first-person explorer. A thin front end over the renderer
// library: a GLFW window (GL 4.5 core), WASD + mouse camera (fly and walk), adaptive
// resolution while moving and progressive accumulation when still, live swaps of
// heightmaps and skies, a Dear ImGui panel and HUD, screenshots, scene saving and
// scripted runs for tests.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "gl/gl.h"  // after GLFW: glad must win the GL declarations (GLFW_INCLUDE_NONE below)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_io.h"
#include "gl/context.h"
#include "gl/program.h"
#include "render/renderer.h"
#include "scene/camera_controller.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using namespace terra;

namespace {

class WindowContext final : public GLContext {
 public:
  GLBackend backend() const override { return GLBackend::Window; }
  std::string platform() const override { return "GLFW window"; }
};

// One scripted event: "TIME COMMAND ARGS..." per line; '#' starts a comment.
//   key W down | key W up | mouse DX DY | sky PATH | heightmap PATH | mode walk|fly
//   screenshot PATH | save PATH | quit
// Paths given to sky and heightmap are relative to the script's folder; screenshot and
// save paths to the current directory.
struct ScriptEvent {
  double time = 0.0;
  std::vector<std::string> words;
};

std::vector<ScriptEvent> loadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open script");
  std::vector<ScriptEvent> events;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ss(line);
    ScriptEvent e;
    if (!(ss >> e.time)) continue;
    for (std::string w; ss >> w;) e.words.push_back(w);
    if (e.words.empty())
      throw InputError(path + ":" + std::to_string(lineNo), "expected a command after the time");
    if ((e.words[0] == "sky" || e.words[0] == "heightmap") && e.words.size() > 1 &&
        fs::path(e.words[1]).is_relative())
      e.words[1] = (fs::path(path).parent_path() / e.words[1]).lexically_normal().string();
    events.push_back(e);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) { return a.time < b.time; });
  return events;
}

std::vector<std::string> siblings(const std::string& path, bool folders) {
  std::vector<std::string> out;
  if (path.empty()) return out;
  fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (dir.empty()) dir = ".";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string ext = imageExtension(e.path().string());
    const bool image = ext == "png" || ext == "tif" || ext == "tiff" || ext == "exr" ||
                       ext == "hdr" || ext == "jpg";
    if ((folders && e.is_directory()) || (!e.is_directory() && image))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Viewer {
  Scene scene;
  TerrainAsset terrain;
  SkyAsset sky;
  std::unique_ptr<Renderer> renderer;
  WindowContext context;
  CameraController camera;
  GLFWwindow* window = nullptr;
  GLuint displayProgram = 0, vao = 0;
  ProgramCache displayPrograms;

  bool captured = false, showPanel = true;
  std::map<int, bool> keys;  // GLFW key -> held
  double mouseDx = 0.0, mouseDy = 0.0, lastX = 0.0, lastY = 0.0;
  bool haveMouse = false;
  bool moved = true;  // restart accumulation
  int samples = 0;    // accumulated at the current view
  int maxSamples = 64;
  double scale = 1.0;  // render resolution / window resolution
  double targetFps = 20.0;
  double lastFrameMs = 0.0, fps = 0.0;
  int renderW = 0, renderH = 0;
  std::string message;  // last load error, shown in the panel
  int frame = 0;
  int compilesAfterStart = 0;
  std::vector<std::string> heightmaps, skies;

  void restartAccumulation() { moved = true; }

  void loadTerrainFile(const std::string& path) {
    Scene s = scene;
    s.terrain.heightmap = path;
    try {
      TerrainAsset t = loadTerrainAsset(s);
      scene = s;
      terrain = std::move(t);
      renderer->setTerrain(terrain);
      camera.setGround([this](double x, double z) {
        return surfaceHeight(terrain.heightfield, terrain.frame, x, z);
      });
      heightmaps = siblings(path, false);
      message.clear();
      restartAccumulation();
    } catch (const InputError& e) {
      message = e.what();  // the old terrain stays
    }
  }

  void loadSkyFile(const std::string& path) {
    Scene s = scene;
    s.sky.type = SkyType::Cubemap;
    s.sky.cubemap = path;
    s.sky.faces = {};
    try {
      SkyAsset k = loadSkyAsset(s);
      scene = s;
      sky = std::move(k);
      renderer->setSky(sky, scene);
      skies = siblings(path, true);
      for (const auto& f : siblings(path, false)) skies.push_back(f);
      message.clear();
      restartAccumulation();
    } catch (const InputError& e) {
      message = e.what();  // the old sky stays
    }
  }

  void cycle(const std::vector<std::string>& list, const std::string& current, int step,
             bool isSky) {
    if (list.empty()) return;
    auto it = std::find(list.begin(), list.end(), current);
    int i = it == list.end() ? 0 : int(it - list.begin());
    i = (i + step + int(list.size())) % int(list.size());
    if (isSky)
      loadSkyFile(list[size_t(i)]);
    else
      loadTerrainFile(list[size_t(i)]);
  }

  void dropped(const std::string& path) {
    // Folders, HDR panoramas and colour images are skies; greyscale images heightmaps.
    std::error_code ec;
    const std::string ext = imageExtension(path);
    if (fs::is_directory(path, ec) || ext == "hdr") return loadSkyFile(path);
    try {
      ImageFileInfo info;
      readImage(path, &info);
      if (info.channels >= 3 && !(info.bitsPerSample == 16 && info.channels == 1))
        return loadSkyFile(path);
    } catch (const InputError& e) {
      message = e.what();
      return;
    }
    loadTerrainFile(path);
  }

  void saveScene(const std::string& path) {
    Scene s = scene;
    s.camera = camera.desc(scene.camera.fovYDeg);
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    s.render.width = w;
    s.render.height = h;
    s.render.spp = std::max(samples, 1);
    std::ofstream(path) << sceneToJson(s);
    std::printf("terramarch-view: saved the shot as %s\n", path.c_str());
  }

  void screenshot(const std::string& path) {
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    std::vector<unsigned char> px(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    Image img = makeImage(w, h, 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          img.pixels[(size_t(y) * w + x) * 3 + c] =
              float(px[(size_t(h - 1 - y) * w + x) * 4 + c]) / 255.0f;
    writePng8(path, img);
    std::printf("terramarch-view: wrote %s (%dx%d)\n", path.c_str(), w, h);
  }

  MoveInput input() const {
    auto held = [&](int k) {
      auto it = keys.find(k);
      return it != keys.end() && it->second;
    };
    MoveInput in;
    in.forward = (held(GLFW_KEY_W) ? 1.0 : 0.0) - (held(GLFW_KEY_S) ? 1.0 : 0.0);
    in.right = (held(GLFW_KEY_D) ? 1.0 : 0.0) - (held(GLFW_KEY_A) ? 1.0 : 0.0);
    in.up = (held(GLFW_KEY_SPACE) ? 1.0 : 0.0) - (held(GLFW_KEY_C) ? 1.0 : 0.0);
    in.run = held(GLFW_KEY_LEFT_SHIFT) || held(GLFW_KEY_RIGHT_SHIFT);
    in.slow = held(GLFW_KEY_LEFT_CONTROL) || held(GLFW_KEY_RIGHT_CONTROL);
    const double sensitivity = 0.12;  // degrees per pixel
    in.yawDeltaDeg = mouseDx * sensitivity;
    in.pitchDeltaDeg = -mouseDy * sensitivity;
    return in;
  }

  void keyPressed(int key) {
    switch (key) {
      case GLFW_KEY_F:
        camera.toggleMode();
        restartAccumulation();
        break;
      case GLFW_KEY_TAB:
        captured = !captured;
        glfwSetInputMode(window, GLFW_CURSOR, captured ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
        haveMouse = false;
        break;
      case GLFW_KEY_H:
        showPanel = !showPanel;
        break;
      case GLFW_KEY_RIGHT_BRACKET:
        cycle(heightmaps, scene.terrain.heightmap, +1, false);
        break;
      case GLFW_KEY_LEFT_BRACKET:
        cycle(heightmaps, scene.terrain.heightmap, -1, false);
        break;
      case GLFW_KEY_PERIOD:
        cycle(skies, scene.sky.cubemap, +1, true);
        break;
      case GLFW_KEY_COMMA:
        cycle(skies, scene.sky.cubemap, -1, true);
        break;
      case GLFW_KEY_F12:
        screenshot("terramarch-shot-" + std::to_string(frame) + ".png");
        break;
      case GLFW_KEY_F5:
        saveScene("terramarch-shot-" + std::to_string(frame) + ".json");
        break;
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window, 1);
        break;
      default:
        break;
    }
  }

  // The HUD: always on screen, top right.
  void hud() {
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    ImGui::SetNextWindowPos(ImVec2(float(w) - 8.0f, 8.0f), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.45f);
    ImGui::Begin("hud", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoFocusOnAppearing |
                     ImGuiWindowFlags_NoNav);
    const glm::dvec3 p = camera.position();
    ImGui::Text("%.1f fps (%.0f ms)  scale %.2f  %dx%d  %d spp", fps, lastFrameMs, scale, renderW,
                renderH, samples);
    ImGui::Text("camera %.1f %.1f %.1f  yaw %.1f  pitch %.1f  %s", p.x, p.y, p.z, camera.yawDeg(),
                camera.pitchDeg(), camera.mode() == CameraController::Mode::Walk ? "walk" : "fly");
    ImGui::Text("method %s, %d steps", methodName(scene.render.method), scene.steps());
    ImGui::End();
  }

  void panel() {
    if (!showPanel) return;
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::Begin("terramarch");
    int method = int(scene.render.method);
    if (ImGui::Combo("method", &method, "cone\0pom\0linear\0")) {
      scene.render.method = MarchMethod(method);
      if (scene.render.method == MarchMethod::Cone && !terrain.cones)
        loadTerrainFile(scene.terrain.heightmap);
      restartAccumulation();
    }
    if (ImGui::SliderInt("steps", &scene.render.steps, 0, 2048)) restartAccumulation();
    float az = float(glm::degrees(std::atan2(scene.sun.direction.x, -scene.sun.direction.z)));
    float el = float(glm::degrees(std::asin(std::clamp(scene.sun.direction.y, -1.0, 1.0))));
    bool sunChanged = ImGui::SliderFloat("sun azimuth", &az, -180.0f, 180.0f);
    sunChanged |= ImGui::SliderFloat("sun elevation", &el, -10.0f, 90.0f);
    if (sunChanged) {
      const double a = glm::radians(double(az)), e = glm::radians(double(el));
      scene.sun.direction = {std::sin(a) * std::cos(e), std::sin(e), -std::cos(a) * std::cos(e)};
      if (scene.sky.type == SkyType::Procedural)
        sky = loadSkyAsset(scene), renderer->setSky(sky, scene);
      restartAccumulation();
    }
    float fog = float(scene.fog.densityPerMetre * 1e4);
    if (ImGui::SliderFloat("fog (1e-4/m)", &fog, 0.0f, 5.0f)) {
      scene.fog.densityPerMetre = double(fog) * 1e-4;
      restartAccumulation();
    }
    float exposure = float(scene.render.exposure);
    if (ImGui::SliderFloat("exposure", &exposure, -4.0f, 4.0f)) scene.render.exposure = exposure;
    ImGui::SliderFloat("target fps", reinterpret_cast<float*>(&targetFpsF), 5.0f, 60.0f);
    if (ImGui::CollapsingHeader("heightmaps ([ ])"))
      for (const auto& h : heightmaps)
        if (ImGui::Selectable(fs::path(h).filename().string().c_str(),
                              h == scene.terrain.heightmap))
          loadTerrainFile(h);
    if (ImGui::CollapsingHeader("skies (, .)"))
      for (const auto& k : skies)
        if (ImGui::Selectable(fs::path(k).filename().string().c_str(), k == scene.sky.cubemap))
          loadSkyFile(k);
    if (!message.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", message.c_str());
    ImGui::TextDisabled(
        "WASD move, mouse look (Tab captures), Shift run, Ctrl slow, Space/C up/down,\n"
        "F fly/walk, [ ] heightmaps, , . skies, F12 screenshot, F5 save scene, H panel");
    ImGui::End();
    targetFps = double(targetFpsF);
  }
  float targetFpsF = 20.0f;

  // Renders one frame: a new sample of the current view, or a fresh low-resolution
  // image while moving.
  void renderFrame() {
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    if (w <= 0 || h <= 0) return;
    scene.camera = camera.desc(scene.camera.fovYDeg);
    if (moved) {
      samples = 0;
    } else if (samples >= maxSamples) {
      return;
    }
    // Moving: resolution that holds the target rate; still: refine at full resolution.
    const double useScale = moved ? scale : 1.0;
    renderW = std::max(16, int(w * useScale));
    renderH = std::max(9, int(h * useScale));
    const size_t before = displayPrograms.size();
    (void)before;
    renderer->renderSample(scene, renderW, renderH, samples);
    if (renderer->lastCompileMs() > 0.0 && frame > 0) ++compilesAfterStart;
    ++samples;
  }

  void display() {
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glUseProgram(displayProgram);
    glBindVertexArray(vao);
    glBindTextureUnit(0, renderer->radianceTexture());
    glProgramUniform1f(displayProgram, 0, 1.0f / float(std::max(samples, 1)));
    glProgramUniform1f(displayProgram, 1, float(std::exp2(scene.render.exposure)));
    glProgramUniform1i(displayProgram, 2, scene.render.toneMap == "aces" ? 0 : 1);
    glProgramUniform2f(displayProgram, 3, float(w), float(h));
    glProgramUniform2f(displayProgram, 4, 1.0f, 1.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
};

Viewer* gViewer = nullptr;

int usage() {
  std::fprintf(
      stderr,
      "usage: terramarch-view SCENE.json [--width W] [--height H] [--script FILE] [--frames N]\n"
      "                      [--screenshot OUT.png] [--stats OUT.json] [--walk] [--target-fps "
      "F]\n");
  return kExitInput;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenePath, scriptPath, screenshotPath, statsPath;
  int width = 960, height = 540, frames = -1;
  bool walk = false;
  double targetFps = 20.0;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "terramarch-view: %s: option needs a value\n", a.c_str());
        std::exit(kExitInput);
      }
      return argv[++i];
    };
    try {
      if (a == "--width")
        width = std::stoi(next());
      else if (a == "--height")
        height = std::stoi(next());
      else if (a == "--script")
        scriptPath = next();
      else if (a == "--frames")
        frames = std::stoi(next());
      else if (a == "--screenshot")
        screenshotPath = next();
      else if (a == "--stats")
        statsPath = next();
      else if (a == "--target-fps")
        targetFps = std::stod(next());
      else if (a == "--walk")
        walk = true;
      else if (a == "--help" || a == "-h") {
        usage();
        return kExitOk;
      } else if (!a.empty() && a[0] == '-') {
        std::fprintf(stderr, "terramarch-view: %s: unknown option\n", a.c_str());
        return kExitInput;
      } else
        scenePath = a;
    } catch (const std::exception&) {
      std::fprintf(stderr, "terramarch-view: %s: expected a number\n", a.c_str());
      return kExitInput;
    }
  }
  if (scenePath.empty() || width < 16 || height < 16) return usage();

  Viewer v;
  gViewer = &v;
  std::vector<ScriptEvent> script;
  try {
    v.scene = loadScene(scenePath);
    if (!scriptPath.empty()) script = loadScript(scriptPath);
    v.sky = loadSkyAsset(v.scene);
    v.terrain = loadTerrainAsset(v.scene);
  } catch (const InputError& e) {
    std::fprintf(stderr, "terramarch-view: %s\n", e.what());
    return kExitInput;
  }

  if (!glfwInit()) {
    std::fprintf(stderr, "terramarch-view: cannot initialise GLFW (no display?)\n");
    return kExitInternal;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  v.window =
      glfwCreateWindow(width, height, ("terramarch - " + v.scene.name).c_str(), nullptr, nullptr);
  if (!v.window) {
    std::fprintf(stderr, "terramarch-view: cannot create a GL 4.5 core window\n");
    glfwTerminate();
    return kExitInternal;
  }
  glfwMakeContextCurrent(v.window);
  glfwSwapInterval(0);
  int status = kExitOk;
  try {
    loadGLForCurrentContext(reinterpret_cast<void* (*)(const char*)>(glfwGetProcAddress));
    v.renderer = std::make_unique<Renderer>(v.context);
    v.renderer->setTerrain(v.terrain);
    v.renderer->setSky(v.sky, v.scene);
    v.displayProgram = v.displayPrograms.get("render/fullscreen.vert", "render/display.frag", 0);
    glCreateVertexArrays(1, &v.vao);
    v.camera = CameraController(v.scene.camera, [&v](double x, double z) {
      return surfaceHeight(v.terrain.heightfield, v.terrain.frame, x, z);
    });
    if (walk) v.camera.setMode(CameraController::Mode::Walk);
    v.targetFps = targetFps;
    v.targetFpsF = float(targetFps);
    v.heightmaps = siblings(v.scene.terrain.heightmap, false);
    v.skies = siblings(v.scene.sky.cubemap, true);
    for (const auto& f : siblings(v.scene.sky.cubemap, false)) v.skies.push_back(f);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui_ImplGlfw_InitForOpenGL(v.window, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");

    glfwSetKeyCallback(v.window, [](GLFWwindow*, int key, int, int action, int) {
      if (ImGui::GetIO().WantCaptureKeyboard) return;
      if (action == GLFW_PRESS) {
        gViewer->keys[key] = true;
        gViewer->keyPressed(key);
      } else if (action == GLFW_RELEASE) {
        gViewer->keys[key] = false;
      }
    });
    glfwSetCursorPosCallback(v.window, [](GLFWwindow*, double x, double y) {
      if (!gViewer->captured) return;
      if (gViewer->haveMouse) {
        gViewer->mouseDx += x - gViewer->lastX;
        gViewer->mouseDy += y - gViewer->lastY;
      }
      gViewer->lastX = x;
      gViewer->lastY = y;
      gViewer->haveMouse = true;
    });
    glfwSetDropCallback(v.window, [](GLFWwindow*, int count, const char** paths) {
      if (count > 0) gViewer->dropped(paths[0]);
    });

    const bool scripted = !script.empty() || frames >= 0;
    size_t nextEvent = 0;
    double scriptTime = 0.0;
    auto last = std::chrono::steady_clock::now();
    std::vector<double> movingFrameMs;
    while (!glfwWindowShouldClose(v.window)) {
      glfwPollEvents();
      auto now = std::chrono::steady_clock::now();
      double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      // Scripted runs advance a fixed 1/30 s per frame so that they are reproducible.
      if (scripted) dt = 1.0 / 30.0;
      scriptTime += dt;
      bool quit = false;
      while (nextEvent < script.size() && script[nextEvent].time <= scriptTime) {
        const auto& w = script[nextEvent++].words;
        const std::string& cmd = w[0];
        auto arg = [&](size_t i) { return i < w.size() ? w[i] : std::string(); };
        if (cmd == "key" && w.size() >= 3) {
          int key = arg(1) == "SPACE"   ? GLFW_KEY_SPACE
                    : arg(1) == "SHIFT" ? GLFW_KEY_LEFT_SHIFT
                                        : int(arg(1)[0]);
          v.keys[key] = arg(2) == "down";
          if (arg(2) == "down") v.keyPressed(key);
        } else if (cmd == "mouse" && w.size() >= 3) {
          v.mouseDx += std::stod(arg(1));
          v.mouseDy += std::stod(arg(2));
        } else if (cmd == "sky")
          v.loadSkyFile(arg(1));
        else if (cmd == "heightmap")
          v.loadTerrainFile(arg(1));
        else if (cmd == "mode")
          v.camera.setMode(arg(1) == "walk" ? CameraController::Mode::Walk
                                            : CameraController::Mode::Fly);
        else if (cmd == "screenshot") {
          v.renderFrame();
          v.display();
          glFinish();
          v.screenshot(arg(1));
        } else if (cmd == "save")
          v.saveScene(arg(1));
        else if (cmd == "quit")
          quit = true;
        else
          std::fprintf(stderr, "terramarch-view: script: unknown command '%s'\n", cmd.c_str());
        if (!v.message.empty()) std::fprintf(stderr, "terramarch-view: %s\n", v.message.c_str());
      }
      if (quit) break;

      if (v.camera.update(v.input(), dt)) v.restartAccumulation();
      v.mouseDx = v.mouseDy = 0.0;

      auto r0 = std::chrono::steady_clock::now();
      const bool wasMoving = v.moved;
      v.renderFrame();
      v.display();
      glFinish();
      v.lastFrameMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
      if (wasMoving) {
        movingFrameMs.push_back(v.lastFrameMs);
        // Hold the target rate: pixel count scales with scale^2.
        // Aim 15% above the target so that the median frame, not just the mean, makes it.
        const double want = 1000.0 / (v.targetFps * 1.15);
        v.scale = std::clamp(v.scale * std::sqrt(want / std::max(v.lastFrameMs, 1.0)), 0.15, 1.0);
      }
      v.moved = false;
      v.fps = 0.9 * v.fps + 0.1 * (1000.0 / std::max(v.lastFrameMs, 0.1));

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      v.hud();
      v.panel();
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(v.window);
      ++v.frame;
      if (frames >= 0 && v.frame >= frames) break;
    }
    if (!screenshotPath.empty()) {
      v.display();
      glFinish();
      v.screenshot(screenshotPath);
    }
    if (!statsPath.empty()) {
      std::vector<double> sorted = movingFrameMs;
      std::sort(sorted.begin(), sorted.end());
      const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
      const glm::dvec3 p = v.camera.position();
      nlohmann::json j = {
          {"frames", v.frame},
          {"camera_position", {p.x, p.y, p.z}},
          {"camera_yaw", v.camera.yawDeg()},
          {"camera_pitch", v.camera.pitchDeg()},
          {"mode", v.camera.mode() == CameraController::Mode::Walk ? "walk" : "fly"},
          {"ground_height", surfaceHeight(v.terrain.heightfield, v.terrain.frame, p.x, p.z)},
          {"moving_frame_ms_median", median},
          {"moving_fps_median", median > 0 ? 1000.0 / median : 0.0},
          {"resolution_scale", v.scale},
          {"samples", v.samples},
          {"heightmap", v.scene.terrain.heightmap},
          {"sky", v.sky.source},
          {"program_compiles_after_start", v.compilesAfterStart},
          {"last_error", v.message}};
      std::ofstream(statsPath) << j.dump(2) << "\n";
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  } catch (const InputError& e) {
    std::fprintf(stderr, "terramarch-view: %s\n", e.what());
    status = kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terramarch-view: %s\n", e.what());
    status = kExitInternal;
  }
  v.renderer.reset();
  glfwDestroyWindow(v.window);
  glfwTerminate();
  return status;
}
