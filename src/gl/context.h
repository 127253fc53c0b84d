// A headless GL 4.5 core context, current on the calling thread, with GL loaded.
#pragma once

#include <memory>
#include <string>

namespace terra {

enum class GLBackend { OSMesa, EGL, Window };

// "osmesa" / "egl"; returns false for anything else.
bool parseBackend(const std::string& name, GLBackend& out);
const char* backendName(GLBackend b);

class GLContext {
 public:
  virtual ~GLContext() = default;
  virtual GLBackend backend() const = 0;
  virtual std::string platform() const = 0;  // "OSMesa", "EGL surfaceless", ...
  std::string renderer() const;              // GL_RENDERER
  std::string version() const;               // GL_VERSION
};

// Loads GL entry points for a context made current elsewhere (the viewer's GLFW window).
void loadGLForCurrentContext(void* (*getProcAddress)(const char*));

// Throws InternalError when the backend is missing or cannot give GL 4.5 core.
std::unique_ptr<GLContext> createHeadlessContext(GLBackend backend);

}  // namespace terra
