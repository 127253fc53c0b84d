// EGL backend with no window: Mesa's surfaceless platform (llvmpipe here), else the
// first EGL device (EGL_EXT_platform_device, the way onto a headless real GPU).
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <string>

#include "core/error.h"
#include "gl/backends.h"

namespace terra::gl_detail {

namespace {

GLProc loadProc(const char* name) {
  return reinterpret_cast<GLProc>(eglGetProcAddress(name));
}

bool hasExtension(const char* list, const char* ext) {
  if (!list) return false;
  const size_t n = std::strlen(ext);
  for (const char* p = list; (p = std::strstr(p, ext)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EGLBackend final : public BackendContext {
 public:
  EGLBackend() {
    const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay && hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
      display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (display_ && tryInit()) platform_ = "EGL surfaceless";
    }
    if (platform_.empty() && getPlatformDisplay &&
        hasExtension(clientExt, "EGL_EXT_platform_device")) {
      auto queryDevices =
          reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      EGLDeviceEXT devices[8];
      EGLint count = 0;
      if (queryDevices && queryDevices(8, devices, &count) && count > 0) {
        display_ = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
        if (display_ && tryInit()) platform_ = "EGL device";
      }
    }
    if (platform_.empty())
      throw InternalError("EGL backend unavailable: no surfaceless or device display");
    if (!eglBindAPI(EGL_OPENGL_API)) throw InternalError("EGL: eglBindAPI(EGL_OPENGL_API) failed");
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint numConfigs = 0;
    // Surfaceless contexts need no config; pass one when the driver offers one.
    eglChooseConfig(display_, configAttribs, &config, 1, &numConfigs);
    const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 4,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 5,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    context_ = eglCreateContext(display_, numConfigs > 0 ? config : EGL_NO_CONFIG_KHR,
                                EGL_NO_CONTEXT, ctxAttribs);
    if (context_ == EGL_NO_CONTEXT)
      throw InternalError("EGL could not create a GL 4.5 core context");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw InternalError("EGL: eglMakeCurrent without a surface failed");
  }
  ~EGLBackend() override {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      // No eglTerminate: the display is the process's one per platform, which the next
      // context reuses (eglInitialize on it again is a no-op) and exit releases. Mesa
      // 22.3's terminate leaks two blocks and then unloads its driver, so that
      // LeakSanitizer can neither attribute nor suppress them (tools/sanitize.sh).
    }
    eglReleaseThread();
  }
  GLProcLoader loader() const override { return &loadProc; }
  std::string description() const override { return platform_; }

 private:
  bool tryInit() {
    EGLint major = 0, minor = 0;
    if (eglInitialize(display_, &major, &minor)) return true;
    display_ = EGL_NO_DISPLAY;
    return false;
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_;
};

}  // namespace

std::unique_ptr<BackendContext> createEGL() {
  return std::make_unique<EGLBackend>();
}

}  // namespace terra::gl_detail
