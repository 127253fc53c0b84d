#include "gl/debug.h"

#include <cstdio>
#include <cstdlib>

#include "gl/gl.h"

namespace terra {

namespace {
bool gVerbose = false;

void GLAPIENTRY onDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                               const GLchar* message, const void*) {
  const bool important = type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH;
  if (!important && !gVerbose) return;
  std::fprintf(stderr, "terramarch: GL %s: %s\n", type == GL_DEBUG_TYPE_ERROR ? "error" : "message",
               message);
}
}  // namespace

void installDebugCallback() {
  const char* env = std::getenv("TERRAMARCH_GL_DEBUG");
  gVerbose = env && env[0] == '1';
  if (!glDebugMessageCallback) return;
  glEnable(GL_DEBUG_OUTPUT);
  if (gVerbose) glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(onDebugMessage, nullptr);
}

}  // namespace terra
