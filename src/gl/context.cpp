#include "gl/context.h"

#include "core/error.h"
#include "gl/backends.h"
#include "gl/debug.h"
#include "gl/gl.h"

namespace terra {

bool parseBackend(const std::string& name, GLBackend& out) {
  if (name == "osmesa") {
    out = GLBackend::OSMesa;
    return true;
  }
  if (name == "egl") {
    out = GLBackend::EGL;
    return true;
  }
  return false;
}

const char* backendName(GLBackend b) {
  switch (b) {
    case GLBackend::OSMesa:
      return "osmesa";
    case GLBackend::EGL:
      return "egl";
    case GLBackend::Window:
      return "window";
  }
  return "?";
}

void loadGLForCurrentContext(void* (*getProcAddress)(const char*)) {
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(getProcAddress));
  if (version == 0 || GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
    throw InternalError("the window's GL context is not GL 4.5 core");
  installDebugCallback();
}

namespace {

class HeadlessContext final : public GLContext {
 public:
  HeadlessContext(GLBackend b, std::unique_ptr<gl_detail::BackendContext> impl)
      : backend_(b), impl_(std::move(impl)) {}
  GLBackend backend() const override { return backend_; }
  std::string platform() const override { return impl_->description(); }

 private:
  GLBackend backend_;
  std::unique_ptr<gl_detail::BackendContext> impl_;
};

}  // namespace

std::string GLContext::renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

std::string GLContext::version() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return s ? s : "";
}

std::unique_ptr<GLContext> createHeadlessContext(GLBackend backend) {
  auto impl = backend == GLBackend::OSMesa ? gl_detail::createOSMesa() : gl_detail::createEGL();
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(impl->loader()));
  if (version == 0)
    throw InternalError(std::string(backendName(backend)) + ": could not load GL entry points");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
    throw InternalError(std::string(backendName(backend)) + ": GL 4.5 core is required");
  installDebugCallback();
  return std::make_unique<HeadlessContext>(backend, std::move(impl));
}

}  // namespace terra
