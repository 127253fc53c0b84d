// terramarch-view's window: a GLFW window (GL 4.5 core) showing a Session's renderer,
// driven by the first-person camera (viewer/camera_controller.h), with adaptive
// resolution while moving and progressive accumulation when still, live swaps of
// heightmaps and skies, a Dear ImGui panel and HUD, screenshots, scene saving and
// scripted runs (viewer/script.h). GLFW's callbacks reach the instance through the
// window's user pointer.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gl/context.h"
#include "gl/program.h"
#include "render/features.h"
#include "render/reprojection.h"
#include "viewer/pacing.h"
#include "render/session.h"
#include "viewer/camera_controller.h"
#include "viewer/script.h"

struct GLFWwindow;

namespace terra {

struct ViewerOptions {
  std::string scenePath;
  int width = 960, height = 540;  // window size, pixels
  std::string scriptPath;         // viewer/script.h; empty for none
  int frames = -1;                // stop after this many frames; -1 runs until closed
  std::string screenshotPath;     // a PNG of the last frame
  std::string statsPath;          // a JSON of the session's figures
  bool walk = false;              // start in walk mode
  double targetFps = 20.0;        // the rate the resolution adapts to while moving
  bool reproject = true;          // moving frames trace a quarter of the pixels and
                                  // reproject the rest (render/reprojection.h)
};

class Viewer final : public ScriptTarget {
 public:
  // Loads the scene and the script (InputError, before any window), then opens the
  // window (InternalError without a display or GL 4.5).
  explicit Viewer(const ViewerOptions& options);
  ~Viewer() override;
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // The frame loop, until the window closes, the frames run out or the script quits;
  // then the screenshot and stats. Returns the exit status.
  int run();

  // ScriptTarget
  void scriptKey(int glfwKey, bool down) override;
  void scriptMouse(double dx, double dy) override;
  void scriptSky(const std::string& path) override;
  void scriptHeightmap(const std::string& path) override;
  void scriptWalk(bool walk) override;
  void scriptScreenshot(const std::string& path) override;
  void scriptSave(const std::string& path) override;

 private:
  class WindowContext;

  static Viewer& of(GLFWwindow* window);
  void installCallbacks();
  void loadHeightmap(const std::string& path);
  void loadSky(const std::string& path);
  void cycle(const std::vector<std::string>& list, const std::string& current, int step,
             bool isSky);
  void dropped(const std::string& path);
  void keyPressed(int key);
  MoveInput input() const;
  void sceneChanged();
  void renderFrame();
  void display();
  void adaptExposure(double dt);
  void hud();
  void panel();
  void screenshot(const std::string& path);
  void saveScene(const std::string& path);
  void writeStats(const std::string& path) const;
  void toggleRecording();
  void recordPath(double dtSeconds);

  ViewerOptions options_;
  std::vector<ScriptEvent> script_;
  LoadedScene pending_;  // the loaded scene until the window's context exists
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<WindowContext> context_;
  std::unique_ptr<Session> session_;
  CameraController camera_;
  unsigned displayProgram_ = 0, vao_ = 0;
  // The display samples every image it shows (the renderer's accumulation, the
  // reprojection's, a preview) through this one sampler (gl::setLinearClampSampling):
  // with the textures' own sampling, the first still frame after a move waited about
  // 60 ms for the driver to compile a variant (a cold Mesa cache).
  unsigned displaySampler_ = 0;
  std::unique_ptr<ProgramCache> displayPrograms_;
  std::unique_ptr<Reprojection> reprojection_;
  bool showingReprojection_ = false;  // the last frame shown is the reprojection's

  bool captured_ = false, showPanel_ = true;
  std::map<int, bool> keys_;  // GLFW key -> held
  double mouseDx_ = 0.0, mouseDy_ = 0.0, lastX_ = 0.0, lastY_ = 0.0;
  bool haveMouse_ = false;
  bool moved_ = true;   // restart the accumulation
  int samples_ = 0;     // complete samples accumulated at the current view
  int tileCursor_ = 0;  // the next tile of the sample being refined, when still
  // The last moving frame, shown where the first full-size sample has not arrived yet.
  unsigned preview_ = 0;            // a GL texture
  float previewInvSamples_ = 0.0f;  // 0: no preview
  int maxSamples_ = 64;
  double scale_ = 1.0;  // render resolution / window resolution, while moving
  // The side of the blocks a reprojected moving frame traces one pixel of (Reprojection).
  int block_ = Reprojection::kMinBlock;
  FramePacer pacer_{Reprojection::kMinBlock, Reprojection::kMaxBlock};
  float targetFps_ = 20.0f;
  double lastFrameMs_ = 0.0, fps_ = 0.0;
  // render.auto_exposure in the viewer: the stops added to render.exposure, adapting to
  // the image's log-average luminance as an eye does (adaptExposure).
  double autoStops_ = 0.0;
  bool haveAutoStops_ = false;
  double sinceAutoExposure_ = 0.0;  // seconds since the image was last measured
  int renderW_ = 0, renderH_ = 0;
  std::string message_;  // the last load error, shown in the panel
  int frame_ = 0;
  int compilesAfterStart_ = 0;
  std::vector<double> allMovingFrameMs_;              // every moving frame
  std::vector<double> movingFrameMs_, stillFrameMs_;  // after the first second, but warm-ups
  std::vector<double> warmUpFrameMs_;  // frames that compiled a program (the driver's JIT)
  bool warmedUpThisFrame_ = false;
  double sessionMs_ = 0.0;
  FeatureMask warmedProgram_ = ~FeatureMask(0);  // the program warmUp last compiled
  double minScale_ = 1.0;                        // the least resolution scale used while moving
  int movingFramesCut_ = 0;  // moving frames whose trace stopped early, out of time (Reprojection)
  std::vector<double> movingScales_;   // the scale of each moving frame after the first second
  std::vector<double> movingBlocks_;   // and its block side (1 without reprojection)
  std::vector<double> movingTraceMs_;  // and its trace, ms (the whole frame without reprojection)
  std::vector<std::pair<int, double>> residentCurve_;  // (frame, MiB), for soak runs
  std::vector<std::string> heightmaps_, skies_;
  // Path recording (R): keys every kRecordIntervalSeconds of the session's time while
  // recording, saved as a scene with camera.path when it stops.
  bool recording_ = false;
  double recordSeconds_ = 0.0, nextKeySeconds_ = 0.0;
  std::vector<CameraKey> recordedKeys_;
  std::vector<std::string> recordedPaths_;
};

}  // namespace terra
