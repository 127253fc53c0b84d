#include "gl/program.h"

#include <chrono>

#include "core/clock.h"
#include "core/error.h"
#include "gl/gl.h"
#include "gl/shader_source.h"

namespace terra {

namespace {

std::string definesText(const ShaderSource& s) {
  std::string out;
  for (const auto& d : s.defines) out += (out.empty() ? "" : ", ") + d;
  return out.empty() ? "(none)" : out;
}

// The info log of a shader or program object, through the matching pair of getters.
std::string infoLog(GLuint object, PFNGLGETSHADERIVPROC getiv, PFNGLGETSHADERINFOLOGPROC getLog) {
  GLint len = 0;
  getiv(object, GL_INFO_LOG_LENGTH, &len);
  std::string log(size_t(len > 0 ? len : 1), '\0');
  getLog(object, len, nullptr, log.data());
  return log.c_str();
}

GLuint compileStage(GLenum stage, const ShaderSource& src) {
  GLuint sh = glCreateShader(stage);
  const char* text = src.text.c_str();
  glShaderSource(sh, 1, &text, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(sh, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(sh);
    throw InternalError("shader compile failed (" + src.files.front() +
                        ", defines: " + definesText(src) + "):\n" + mapShaderLog(log.c_str(), src));
  }
  return sh;
}

}  // namespace

ProgramCache::~ProgramCache() {
  for (auto& [key, prog] : programs_) glDeleteProgram(prog);
}

unsigned ProgramCache::get(const std::string& vertexPath, const std::string& fragmentPath,
                           const std::vector<std::string>& defines) {
  auto key = std::make_tuple(vertexPath, fragmentPath, defines);
  if (auto it = programs_.find(key); it != programs_.end()) {
    lastCompileMs_ = 0.0;
    return it->second;
  }
  auto t0 = std::chrono::steady_clock::now();
  const ShaderSource vs = resolveShader(shaderRoot(), vertexPath, defines);
  const ShaderSource fs = resolveShader(shaderRoot(), fragmentPath, defines);
  GLuint v = compileStage(GL_VERTEX_SHADER, vs);
  GLuint f = 0;
  try {
    f = compileStage(GL_FRAGMENT_SHADER, fs);
  } catch (...) {
    glDeleteShader(v);
    throw;
  }
  GLuint prog = glCreateProgram();
  glAttachShader(prog, v);
  glAttachShader(prog, f);
  glLinkProgram(prog);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(prog, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(prog);
    throw InternalError("program link failed (" + fragmentPath + ", defines: " + definesText(fs) +
                        "):\n" + mapShaderLog(log.c_str(), fs));
  }
  lastCompileMs_ = msSince(t0);
  programs_[key] = prog;
  return prog;
}

}  // namespace terra
