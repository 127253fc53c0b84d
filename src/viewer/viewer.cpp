#include "viewer/viewer.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "gl/gl.h"  // after GLFW: glad must win the GL declarations (GLFW_INCLUDE_NONE)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/memory.h"
#include "core/tonemap.h"
#include "gl/objects.h"
#include "render/camera.h"
#include "render/frame_setup.h"
#include "scene/enums.h"
#include "terrain/heightfield.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

// The images and folders beside path: what [ ] and , . cycle through.
std::vector<std::string> siblings(const std::string& path, bool folders) {
  std::vector<std::string> out;
  if (path.empty()) return out;
  fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (dir.empty()) dir = ".";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string ext = imageExtension(e.path().string());
    const bool image = ext == "png" || ext == "tif" || ext == "tiff" || ext == "exr" ||
                       ext == "hdr" || ext == "jpg" ||
                       (!folders && isRawHeightmap(e.path().string()));
    if ((folders && e.is_directory()) || (!e.is_directory() && image))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> skySiblings(const std::string& path) {
  std::vector<std::string> out = siblings(path, true);
  for (const auto& f : siblings(path, false)) out.push_back(f);
  return out;
}

}  // namespace

class Viewer::WindowContext final : public GLContext {
 public:
  GLBackend backend() const override { return GLBackend::Window; }
  std::string platform() const override { return "GLFW window"; }
};

Viewer::Viewer(const ViewerOptions& options) : options_(options) {
  // Everything the user gave is read before a window exists, so bad input exits 2.
  // An interactive session renders frames without end: an auto method bakes its cone map.
  pending_ = loadSceneAssets(options.scenePath, {}, kUnboundedWork);
  if (!options.scriptPath.empty()) script_ = loadScript(options.scriptPath);

  if (!glfwInit()) throw InternalError("cannot initialise GLFW (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(options.width, options.height,
                             ("terramarch - " + pending_.scene.name).c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw InternalError("cannot create a GL 4.5 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);
  loadGLForCurrentContext(reinterpret_cast<void* (*)(const char*)>(glfwGetProcAddress));
  context_ = std::make_unique<WindowContext>();
  session_ = std::make_unique<Session>(std::move(pending_), *context_);
  displayPrograms_ = std::make_unique<ProgramCache>();
  displayProgram_ = displayPrograms_->get("render/fullscreen.vert", "render/display.frag");
  reprojection_ = std::make_unique<Reprojection>();
  glCreateVertexArrays(1, &vao_);
  glCreateSamplers(1, &displaySampler_);
  gl::setLinearClampSampling(displaySampler_);
  camera_ = CameraController(session_->scene().camera, [this](double x, double z) {
    return surfaceHeight(session_->terrain().heightfield, session_->terrain().frame, x, z);
  });
  if (options.walk) camera_.setMode(CameraController::Mode::Walk);
  targetFps_ = float(options.targetFps);
  heightmaps_ = siblings(session_->scene().terrain.heightmap, false);
  skies_ = skySiblings(session_->scene().sky.cubemap);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 450 core");
  installCallbacks();
}

Viewer::~Viewer() {
  if (ImGui::GetCurrentContext()) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  // GL objects before the window that holds their context.
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (displaySampler_) glDeleteSamplers(1, &displaySampler_);
  if (preview_) glDeleteTextures(1, &preview_);
  displayPrograms_.reset();
  session_.reset();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

Viewer& Viewer::of(GLFWwindow* window) {
  return *static_cast<Viewer*>(glfwGetWindowUserPointer(window));
}

void Viewer::installCallbacks() {
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    if (action == GLFW_PRESS) of(w).scriptKey(key, true);
    if (action == GLFW_RELEASE) of(w).scriptKey(key, false);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    Viewer& v = of(w);
    if (!v.captured_) return;
    if (v.haveMouse_) v.scriptMouse(x - v.lastX_, y - v.lastY_);
    v.lastX_ = x;
    v.lastY_ = y;
    v.haveMouse_ = true;
  });
  glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
    if (count > 0) of(w).dropped(paths[0]);
  });
}

void Viewer::scriptKey(int key, bool down) {
  keys_[key] = down;
  if (down) keyPressed(key);
}

void Viewer::scriptMouse(double dx, double dy) {
  mouseDx_ += dx;
  mouseDy_ += dy;
}

void Viewer::scriptSky(const std::string& path) {
  loadSky(path);
}

void Viewer::scriptHeightmap(const std::string& path) {
  loadHeightmap(path);
}

void Viewer::scriptWalk(bool walk) {
  camera_.setMode(walk ? CameraController::Mode::Walk : CameraController::Mode::Fly);
}

void Viewer::scriptScreenshot(const std::string& path) {
  renderFrame();
  display();
  glFinish();
  screenshot(path);
}

void Viewer::scriptSave(const std::string& path) {
  saveScene(path);
}

// What the viewer shows changed other than by the camera: the reprojection's history
// shows the old scene, so it is dropped.
void Viewer::sceneChanged() {
  moved_ = true;
  reprojection_->reset();
}

void Viewer::loadHeightmap(const std::string& path) {
  try {
    session_->swapHeightmap(path);
    heightmaps_ = siblings(path, false);
    message_.clear();
    sceneChanged();
  } catch (const InputError& e) {
    message_ = e.what();  // the old terrain stays
    std::fprintf(stderr, "terramarch-view: %s\n", message_.c_str());
  }
}

void Viewer::loadSky(const std::string& path) {
  try {
    session_->swapSky(path);
    skies_ = skySiblings(path);
    message_.clear();
    sceneChanged();
  } catch (const InputError& e) {
    message_ = e.what();  // the old sky stays
    std::fprintf(stderr, "terramarch-view: %s\n", message_.c_str());
  }
}

void Viewer::cycle(const std::vector<std::string>& list, const std::string& current, int step,
                   bool isSky) {
  if (list.empty()) return;
  auto it = std::find(list.begin(), list.end(), current);
  int i = it == list.end() ? 0 : int(it - list.begin());
  i = (i + step + int(list.size())) % int(list.size());
  if (isSky)
    loadSky(list[size_t(i)]);
  else
    loadHeightmap(list[size_t(i)]);
}

void Viewer::dropped(const std::string& path) {
  // Folders, HDR panoramas and colour images are skies; greyscale images heightmaps.
  std::error_code ec;
  const std::string ext = imageExtension(path);
  if (fs::is_directory(path, ec) || ext == "hdr") return loadSky(path);
  try {
    ImageFileInfo info;
    readImage(path, &info);
    if (info.channels >= 3 && !(info.bitsPerSample == 16 && info.channels == 1))
      return loadSky(path);
  } catch (const InputError& e) {
    message_ = e.what();
    return;
  }
  loadHeightmap(path);
}

void Viewer::saveScene(const std::string& path) {
  Scene s = session_->scene();
  s.camera = camera_.desc(s.camera.fovYDeg);
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  s.render.width = w;
  s.render.height = h;
  s.render.spp = std::max(samples_, 1);
  try {
    writeFileAtomically(path, sceneToJson(s));
    std::printf("terramarch-view: saved the shot as %s\n", path.c_str());
  } catch (const InputError& e) {
    message_ = e.what();
  }
}

namespace {

// A recorded key every quarter second: dense enough that the Catmull-Rom spline through
// the keys follows a walk and a turn of the mouse (scene/camera_path.h).
constexpr double kRecordIntervalSeconds = 0.25;
// The look-at point of a key, this far along the view: far enough that the spline's
// interpolation of it turns the view smoothly, near enough to keep float precision.
constexpr double kLookAtMetres = 10.0;

}  // namespace

void Viewer::recordPath(double dtSeconds) {
  if (!recording_) return;
  recordSeconds_ += dtSeconds;
  if (recordSeconds_ < nextKeySeconds_ - 1e-6) return;
  nextKeySeconds_ += kRecordIntervalSeconds;
  const CameraDesc desc = camera_.desc(session_->scene().camera.fovYDeg);
  const CameraBasis basis = makeCamera(desc);
  recordedKeys_.push_back(
      {recordSeconds_, desc.position, desc.position + kLookAtMetres * basis.forward});
}

// R starts a recording (its first key is the camera now) and stops it: the path is saved
// beside the shots as terramarch-path-FRAME.json, a scene whose camera.path a shot list
// renders as frames (docs/batch.md) and which the viewer opens at camera.time 0.
void Viewer::toggleRecording() {
  if (!recording_) {
    recording_ = true;
    recordSeconds_ = nextKeySeconds_ = 0.0;  // a key at time 0
    recordedKeys_.clear();
    recordPath(0.0);
    return;
  }
  // The last key where the camera stopped, unless one was taken there.
  if (recordedKeys_.back().timeSeconds < recordSeconds_ - 1e-6) {
    nextKeySeconds_ = recordSeconds_;
    recordPath(0.0);
  }
  recording_ = false;
  if (recordedKeys_.size() < 2) {
    message_ =
        "path recording: too short to save (stop it a quarter second or more after starting)";
    std::fprintf(stderr, "terramarch-view: %s\n", message_.c_str());
    return;
  }
  Scene s = session_->scene();
  s.camera = camera_.desc(s.camera.fovYDeg);
  s.camera.path = recordedKeys_;
  s.camera.timeSeconds = 0.0;
  s.camera.position = recordedKeys_.front().position;
  s.camera.hasLookAt = true;
  s.camera.lookAt = recordedKeys_.front().lookAt;
  const std::string path = "terramarch-path-" + std::to_string(frame_) + ".json";
  try {
    writeFileAtomically(path, sceneToJson(s));
    recordedPaths_.push_back(path);
    std::printf("terramarch-view: saved the path (%zu keys, %.2f s) as %s\n", recordedKeys_.size(),
                recordedKeys_.back().timeSeconds, path.c_str());
  } catch (const InputError& e) {
    message_ = e.what();
  }
}

void Viewer::screenshot(const std::string& path) {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<unsigned char> px(size_t(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  Image img = makeImage(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.pixels[(size_t(y) * w + x) * 3 + c] =
            float(px[(size_t(h - 1 - y) * w + x) * 4 + c]) / 255.0f;
  try {
    writePng8(path, img);
    std::printf("terramarch-view: wrote %s (%dx%d)\n", path.c_str(), w, h);
  } catch (const InputError& e) {
    message_ = e.what();
  }
}

MoveInput Viewer::input() const {
  auto held = [&](int k) {
    auto it = keys_.find(k);
    return it != keys_.end() && it->second;
  };
  MoveInput in;
  in.forward = (held(GLFW_KEY_W) ? 1.0 : 0.0) - (held(GLFW_KEY_S) ? 1.0 : 0.0);
  in.right = (held(GLFW_KEY_D) ? 1.0 : 0.0) - (held(GLFW_KEY_A) ? 1.0 : 0.0);
  in.up = (held(GLFW_KEY_SPACE) ? 1.0 : 0.0) - (held(GLFW_KEY_C) ? 1.0 : 0.0);
  in.run = held(GLFW_KEY_LEFT_SHIFT) || held(GLFW_KEY_RIGHT_SHIFT);
  in.slow = held(GLFW_KEY_LEFT_CONTROL) || held(GLFW_KEY_RIGHT_CONTROL);
  const double sensitivity = 0.12;  // degrees per pixel
  in.yawDeltaDeg = mouseDx_ * sensitivity;
  in.pitchDeltaDeg = -mouseDy_ * sensitivity;
  return in;
}

void Viewer::keyPressed(int key) {
  const Scene& scene = session_->scene();
  switch (key) {
    case GLFW_KEY_F:
      camera_.toggleMode();
      moved_ = true;
      break;
    case GLFW_KEY_TAB:
      captured_ = !captured_;
      glfwSetInputMode(window_, GLFW_CURSOR, captured_ ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
      haveMouse_ = false;
      break;
    case GLFW_KEY_H:
      showPanel_ = !showPanel_;
      break;
    case GLFW_KEY_RIGHT_BRACKET:
      cycle(heightmaps_, scene.terrain.heightmap, +1, false);
      break;
    case GLFW_KEY_LEFT_BRACKET:
      cycle(heightmaps_, scene.terrain.heightmap, -1, false);
      break;
    case GLFW_KEY_PERIOD:
      cycle(skies_, scene.sky.cubemap, +1, true);
      break;
    case GLFW_KEY_COMMA:
      cycle(skies_, scene.sky.cubemap, -1, true);
      break;
    case GLFW_KEY_F12:
      screenshot("terramarch-shot-" + std::to_string(frame_) + ".png");
      break;
    case GLFW_KEY_F5:
      saveScene("terramarch-shot-" + std::to_string(frame_) + ".json");
      break;
    case GLFW_KEY_R:
      toggleRecording();
      break;
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window_, 1);
      break;
    default:
      break;
  }
}

// The HUD: always on screen, top right.
void Viewer::hud() {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  ImGui::SetNextWindowPos(ImVec2(float(w) - 8.0f, 8.0f), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.45f);
  ImGui::Begin("hud", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoFocusOnAppearing |
                   ImGuiWindowFlags_NoNav);
  const glm::dvec3 p = camera_.position();
  const Scene& scene = session_->scene();
  ImGui::Text("%.1f fps (%.0f ms)  scale %.2f  %dx%d  %d spp  %s", fps_, lastFrameMs_, scale_,
              renderW_, renderH_, samples_,
              !showingReprojection_ ? ""
              : block_ == 2         ? "1/4 traced"
              : block_ == 3         ? "1/9 traced"
                                    : "1/16 traced");
  ImGui::Text("camera %.1f %.1f %.1f  yaw %.1f  pitch %.1f  %s", p.x, p.y, p.z, camera_.yawDeg(),
              camera_.pitchDeg(), camera_.mode() == CameraController::Mode::Walk ? "walk" : "fly");
  if (recording_)
    ImGui::TextColored(ImVec4(1.0f, 0.3f, 0.3f, 1.0f), "REC %.1f s, %zu keys (R stops)",
                       recordSeconds_, recordedKeys_.size());
  ImGui::Text("method %s, %d steps", enumName(scene.render.method),
              marchBudget(scene, session_->terrain().heightfield));
  ImGui::End();
}

void Viewer::panel() {
  if (!showPanel_) return;
  Scene& scene = session_->scene();
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::Begin("terramarch");
  int method = int(scene.render.method);
  static const std::string kMethods = enumComboItems<MarchMethod>();
  if (ImGui::Combo("method", &method, kMethods.c_str())) {
    try {
      session_->setMethod(MarchMethod(method));
    } catch (const InputError& e) {
      message_ = e.what();
    }
    sceneChanged();
  }
  if (ImGui::SliderInt("steps", &scene.render.steps, 0, 2048)) sceneChanged();
  float az = float(glm::degrees(std::atan2(scene.sun.direction.x, -scene.sun.direction.z)));
  float el = float(glm::degrees(std::asin(std::clamp(scene.sun.direction.y, -1.0, 1.0))));
  bool sunChanged = ImGui::SliderFloat("sun azimuth", &az, -180.0f, 180.0f);
  bool sunReleased = ImGui::IsItemDeactivatedAfterEdit();
  sunChanged |= ImGui::SliderFloat("sun elevation", &el, -10.0f, 90.0f);
  sunReleased |= ImGui::IsItemDeactivatedAfterEdit();
  const bool procedural = scene.sky.type == SkyType::Procedural;
  if (sunChanged) {
    const double a = glm::radians(double(az)), e = glm::radians(double(el));
    scene.sun.direction = {std::sin(a) * std::cos(e), std::sin(e), -std::cos(a) * std::cos(e)};
    // While the sun is dragged the sky follows it without its clouds (a clear sky is
    // quick); they come back when the slider is let go.
    if (procedural) session_->reloadSky(/*preview=*/scene.sky.clouds.any());
    sceneChanged();
  }
  if (sunReleased && procedural && scene.sky.clouds.any()) {
    session_->reloadSky();
    sceneChanged();
  }
  float fog = float(scene.fog.densityPerMetre * 1e4);
  if (ImGui::SliderFloat("fog (1e-4/m)", &fog, 0.0f, 5.0f)) {
    scene.fog.densityPerMetre = double(fog) * 1e-4;
    sceneChanged();
  }
  float exposure = float(scene.render.exposure);
  if (ImGui::SliderFloat("exposure", &exposure, -4.0f, 4.0f)) scene.render.exposure = exposure;
  ImGui::SameLine();
  ImGui::Checkbox("auto", &scene.render.autoExposure);  // adds the measured stops
  ImGui::SliderFloat("target fps", &targetFps_, 5.0f, 60.0f);
  ImGui::SameLine();
  // Moving: trace a quarter of the pixels, reproject the rest; a history left from before
  // the switch would be stale.
  if (ImGui::Checkbox("reproject", &options_.reproject)) reprojection_->reset();
  if (ImGui::CollapsingHeader("heightmaps ([ ])"))
    for (const auto& h : heightmaps_)
      if (ImGui::Selectable(fs::path(h).filename().string().c_str(), h == scene.terrain.heightmap))
        loadHeightmap(h);
  if (ImGui::CollapsingHeader("skies (, .)"))
    for (const auto& k : skies_)
      if (ImGui::Selectable(fs::path(k).filename().string().c_str(), k == scene.sky.cubemap))
        loadSky(k);
  if (!message_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", message_.c_str());
  ImGui::TextDisabled(
      "WASD move, mouse look (Tab captures), Shift run, Ctrl slow, Space/C up/down,\n"
      "F fly/walk, [ ] heightmaps, , . skies, F12 screenshot, F5 save scene, R record path, H "
      "panel");
  ImGui::End();
}

// Still refinement: tiles of 128 x 32 pixels, as many a frame as fit in the budget. Two
// of llvmpipe's 64-pixel bins side by side, so that both of its threads work on every
// tile (a tile within one bin leaves one idle), and a third of a 96-pixel square's area,
// so that a costly tile (glass, metal) stays well inside the budget.
constexpr int kRefineTileWidth = 128, kRefineTileHeight = 32;
constexpr double kRefineBudgetMs = 35.0;

// Renders one frame: more tiles of the current view's samples while still, or a fresh
// low-resolution image while moving.
void Viewer::renderFrame() {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  if (w <= 0 || h <= 0) return;
  Scene& scene = session_->scene();
  scene.camera = camera_.desc(scene.camera.fovYDeg);
  // Moving: resolution that holds the target rate; still: refine at full resolution.
  const double useScale = moved_ ? scale_ : 1.0;
  int renderW = std::max(16, int(w * useScale)), renderH = std::max(9, int(h * useScale));
  const bool reprojecting = moved_ && options_.reproject;
  if (reprojecting) {
    const glm::ivec2 whole = Reprojection::imageSize(renderW, renderH, block_);
    renderW = whole.x;
    renderH = whole.y;
  }
  // A new view, or a new size (the first still frame after a reduced moving one), starts
  // a new accumulation: samples of another size must not be summed with these (they
  // were, after a sky swap on a loaded machine, and the image came out too dark).
  if (moved_ || renderW != renderW_ || renderH != renderH_) {
    // Stopping after a move: the moving frame stands in for the pixels that the first
    // full-size sample has not reached yet (display.frag).
    previewInvSamples_ = 0.0f;
    if (!moved_ && samples_ > 0) {
      if (preview_) glDeleteTextures(1, &preview_);
      glCreateTextures(GL_TEXTURE_2D, 1, &preview_);
      glTextureStorage2D(preview_, 1, GL_RGBA32F, renderW_, renderH_);  // shown by displaySampler_
      glCopyImageSubData(
          showingReprojection_ ? reprojection_->texture() : session_->renderer().radianceTexture(),
          GL_TEXTURE_2D, 0, 0, 0, 0, preview_, GL_TEXTURE_2D, 0, 0, 0, 0, renderW_, renderH_, 1);
      previewInvSamples_ = 1.0f / float(samples_);
    }
    samples_ = 0;
    tileCursor_ = 0;
  } else if (samples_ >= maxSamples_) {
    return;
  }
  renderW_ = renderW;
  renderH_ = renderH;
  Renderer& renderer = session_->renderer();
  // The program compiled up front (a one-pixel draw): the first frame that uses it would
  // otherwise wait for the driver's JIT (about half a second on llvmpipe).
  if (const FeatureMask features = programFeatures(scene); warmedProgram_ != features) {
    renderer.warmUp(scene, renderW_, renderH_);
    warmedProgram_ = features;
    warmedUpThisFrame_ = true;
    samples_ = 0;
    tileCursor_ = 0;
  }
  showingReprojection_ = reprojecting;
  if (reprojecting) {
    // A frame that turns out dearer than the last ones stops tracing in time (a glass
    // orb that fills the view, at once): what it leaves comes from the history.
    reprojection_->frame(renderer, scene, renderW_, renderH_, block_,
                         pacer_.traceBudgetMs(targetFps_, {scale_, block_}));
    if (reprojection_->lastTracedFraction() < 1.0) ++movingFramesCut_;
    ++samples_;
  } else if (moved_) {
    renderer.renderSample(scene, renderW_, renderH_, samples_);
    ++samples_;
  } else {
    // Still: refinement a tile at a time, as many as fit the frame's budget, so that
    // input is read between them however slow a full sample is. A tile is started only
    // where one as slow as the slowest this frame would still end within the budget.
    const int tiles = Renderer::tileCount(renderW_, renderH_, kRefineTileWidth, kRefineTileHeight);
    const auto t0 = std::chrono::steady_clock::now();
    double slowestTileMs = 0.0;
    do {
      const auto tileStart = std::chrono::steady_clock::now();
      renderer.renderSampleTiles(scene, renderW_, renderH_, samples_, tileCursor_, tileCursor_ + 1,
                                 kRefineTileWidth, kRefineTileHeight);
      glFinish();
      slowestTileMs = std::max(slowestTileMs, msSince(tileStart));
      if (++tileCursor_ == tiles) {
        tileCursor_ = 0;
        ++samples_;
        previewInvSamples_ = 0.0f;  // every pixel has a sample of its own now
      }
    } while (samples_ < maxSamples_ && msSince(t0) + slowestTileMs < kRefineBudgetMs);
  }
  if (renderer.lastCompileMs() > 0.0 && frame_ > 0) ++compilesAfterStart_;
}

// The accumulated image is measured every kAutoExposureSeconds (a read-back of the
// rendered region, a few milliseconds at 640x360), and the exposure moves towards its
// autoExposureStops with a time constant of kAutoExposureAdaptSeconds, so that walking
// from shade into sun brightens and darkens the view smoothly rather than at once.
void Viewer::adaptExposure(double dt) {
  constexpr double kAutoExposureSeconds = 0.1, kAutoExposureAdaptSeconds = 0.4;
  const Scene& scene = session_->scene();
  sinceAutoExposure_ += dt;
  if (!scene.render.autoExposure || samples_ == 0 || renderW_ <= 0 || renderH_ <= 0) return;
  if (haveAutoStops_ && sinceAutoExposure_ < kAutoExposureSeconds) return;
  // A reprojected frame is measured by its interleaved trace, the renderer's own target.
  const int w = showingReprojection_ ? renderW_ / block_ : renderW_;
  const int h = showingReprojection_ ? renderH_ / block_ : renderH_;
  std::vector<float> rgba(size_t(w) * h * 4);
  glGetTextureSubImage(session_->renderer().radianceTexture(), 0, 0, 0, 0, w, h, 1, GL_RGBA,
                       GL_FLOAT, GLsizei(rgba.size() * sizeof(float)), rgba.data());
  Image mean = makeImage(w, h, 3);
  for (size_t p = 0; p < size_t(w) * h; ++p) {
    const float inv = rgba[p * 4 + 3] > 0.5f ? 1.0f / rgba[p * 4 + 3] : 0.0f;  // per-pixel count
    for (int c = 0; c < 3; ++c) mean.pixels[p * 3 + c] = rgba[p * 4 + c] * inv;
  }
  const double target = autoExposureStops(mean);
  autoStops_ =
      haveAutoStops_
          ? autoStops_ + (target - autoStops_) *
                             (1.0 - std::exp(-sinceAutoExposure_ / kAutoExposureAdaptSeconds))
          : target;
  haveAutoStops_ = true;
  sinceAutoExposure_ = 0.0;
}

void Viewer::display() {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  const Scene& scene = session_->scene();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glUseProgram(displayProgram_);
  glBindVertexArray(vao_);
  glBindTextureUnit(ids::kUnitDisplayInput, showingReprojection_
                                                ? reprojection_->texture()
                                                : session_->renderer().radianceTexture());
  // Unit 1 must hold a texture even without a preview; the uniform then ignores it.
  glBindTextureUnit(ids::kUnitDisplayPreview,
                    preview_ ? preview_ : session_->renderer().radianceTexture());
  glProgramUniform1f(displayProgram_, 0, preview_ ? previewInvSamples_ : 0.0f);
  const double stops = scene.render.exposure + (scene.render.autoExposure ? autoStops_ : 0.0);
  glProgramUniform1f(displayProgram_, 1, float(std::exp2(stops)));
  glProgramUniform1i(displayProgram_, 2, int(scene.render.toneMap));
  glProgramUniform2f(displayProgram_, 3, float(w), float(h));
  glProgramUniform2f(displayProgram_, 4, 1.0f, 1.0f);
  glProgramUniform1i(displayProgram_, 5, showingReprojection_ ? 1 : 0);
  glBindSampler(ids::kUnitDisplayInput, displaySampler_);
  glBindSampler(ids::kUnitDisplayPreview, displaySampler_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // The units are the renderer's too, which samples through the textures' own state.
  glBindSampler(ids::kUnitDisplayInput, 0);
  glBindSampler(ids::kUnitDisplayPreview, 0);
}

namespace {

// The median, 95th percentile, least and greatest of one value per frame (zeros for
// none): frame times, ms, or resolution scales.
nlohmann::json perFrameSummary(std::vector<double> v) {
  if (v.empty()) return {{"median", 0.0}, {"p95", 0.0}, {"min", 0.0}, {"max", 0.0}, {"frames", 0}};
  std::sort(v.begin(), v.end());
  return {{"median", v[v.size() / 2]},
          {"p95", v[std::min(v.size() - 1, v.size() * 95 / 100)]},
          {"min", v.front()},
          {"max", v.back()},
          {"frames", v.size()}};
}

}  // namespace

void Viewer::writeStats(const std::string& path) const {
  std::vector<double> sorted = allMovingFrameMs_;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  const glm::dvec3 p = camera_.position();
  const TerrainAsset& terrain = session_->terrain();
  const Scene& scene = session_->scene();
  nlohmann::json j = {
      {"frames", frame_},
      {"camera_position", {p.x, p.y, p.z}},
      {"camera_yaw", camera_.yawDeg()},
      {"camera_pitch", camera_.pitchDeg()},
      {"mode", camera_.mode() == CameraController::Mode::Walk ? "walk" : "fly"},
      {"ground_height", surfaceHeight(terrain.heightfield, terrain.frame, p.x, p.z)},
      {"moving_frame_ms_median", median},
      {"moving_fps_median", median > 0 ? 1000.0 / median : 0.0},
      {"resolution_scale", scale_},
      {"resolution_scale_min", minScale_},
      {"resolution_scale_moving", perFrameSummary(movingScales_)},
      {"interleave_block_moving", perFrameSummary(movingBlocks_)},
      {"moving_trace_ms", perFrameSummary(movingTraceMs_)},
      {"moving_frames_cut", movingFramesCut_},
      {"reproject", options_.reproject},
      {"moving_frame_ms", perFrameSummary(movingFrameMs_)},
      {"still_frame_ms", perFrameSummary(stillFrameMs_)},
      {"warm_up_frame_ms", perFrameSummary(warmUpFrameMs_)},
      {"auto_exposure_stops", scene.render.autoExposure ? autoStops_ : 0.0},
      {"samples", samples_},
      {"heightmap", session_->scene().terrain.heightmap},
      {"sky", session_->sky().source},
      {"program_compiles_after_start", compilesAfterStart_},
      {"last_error", message_},
      {"resident_mib_by_frame", residentCurve_},
      {"recording", recording_},
      {"recorded_paths", recordedPaths_}};
  writeFileAtomically(path, j.dump(2) + "\n");
}

int Viewer::run() {
  const bool scripted = !script_.empty() || options_.frames >= 0;
  size_t nextEvent = 0;
  double scriptTime = 0.0;
  auto last = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(window_)) {
    glfwPollEvents();
    auto now = std::chrono::steady_clock::now();
    double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    // Scripted runs advance a fixed 1/30 s per frame so that they are reproducible.
    if (scripted) dt = 1.0 / 30.0;
    scriptTime += dt;
    if (!playScript(script_, nextEvent, scriptTime, *this)) break;

    if (camera_.update(input(), dt)) moved_ = true;
    recordPath(dt);
    mouseDx_ = mouseDy_ = 0.0;

    auto r0 = std::chrono::steady_clock::now();
    const bool wasMoving = moved_;
    const double usedScale = scale_;
    const int usedBlock = moved_ && options_.reproject ? block_ : 1;
    warmedUpThisFrame_ = false;
    renderFrame();
    adaptExposure(dt);
    display();
    glFinish();
    lastFrameMs_ = msSince(r0);
    sessionMs_ += lastFrameMs_;
    // The distributions leave out the first second (start-up: loading) and report apart
    // the frames that compiled a program (the first, and any after a change of the
    // scene's features): the driver's JIT of a whole program takes a second or more on
    // llvmpipe, and says nothing of the frame rate.
    const bool counted = sessionMs_ > 1000.0 && !warmedUpThisFrame_;
    if (warmedUpThisFrame_) warmUpFrameMs_.push_back(lastFrameMs_);
    if (counted) (wasMoving ? movingFrameMs_ : stillFrameMs_).push_back(lastFrameMs_);
    // A reprojected frame's trace is its own part of the frame; otherwise all of it traces.
    const double traceMs = usedBlock > 1 ? reprojection_->lastTraceMs() : lastFrameMs_;
    const double tracedFraction = usedBlock > 1 ? reprojection_->lastTracedFraction() : 1.0;
    if (counted && wasMoving) {
      movingScales_.push_back(usedScale);
      movingBlocks_.push_back(usedBlock);
      movingTraceMs_.push_back(traceMs);
    }
    if (wasMoving) allMovingFrameMs_.push_back(lastFrameMs_);
    // A warm-up's time is the JIT's, not the pixels': the scale does not learn from it.
    if (wasMoving && !warmedUpThisFrame_) {
      // Hold the target rate (viewer/pacing.h).
      const MovingResolution next =
          pacer_.update(targetFps_, options_.reproject, {usedScale, usedBlock}, lastFrameMs_,
                        traceMs, tracedFraction);
      scale_ = next.scale;
      block_ = next.block;
      minScale_ = std::min(minScale_, scale_);
    }
    moved_ = false;
    fps_ = 0.9 * fps_ + 0.1 * (1000.0 / std::max(lastFrameMs_, 0.1));

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    hud();
    panel();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(window_);
    ++frame_;
    // The soak's curve: resident memory every 100 frames (and at the first).
    if (frame_ == 1 || frame_ % 100 == 0) residentCurve_.push_back({frame_, residentMebibytes()});
    if (options_.frames >= 0 && frame_ >= options_.frames) break;
  }
  if (!options_.screenshotPath.empty()) {
    display();
    glFinish();
    screenshot(options_.screenshotPath);
  }
  if (!options_.statsPath.empty()) writeStats(options_.statsPath);
  return kExitOk;
}

}  // namespace terra
