// Shader source assembly without GL: resolves #include "path" (relative to the shader
// root, each file once), injects #define lines after #version, and emits
// "#line N S" directives so that a driver's log line can be mapped back to the file
// and line it came from. GLSL's #line takes a source-string number, not a name;
// ShaderSource::files gives the name for each number. Mesa reports every line against
// source string 0, so N also carries S: line L of file S is S * kShaderFileLineStride + L.
#pragma once

#include <string>
#include <vector>

namespace terra {

inline constexpr int kShaderFileLineStride = 100000;  // above any shader file's length

struct ShaderSource {
  std::string text;
  std::vector<std::string> files;  // files[S] is the file of "#line N S"
  std::vector<std::string> defines;
};

// Throws InternalError on a missing file or an include cycle: shaders are ours.
ShaderSource resolveShader(const std::string& root, const std::string& relPath,
                           const std::vector<std::string>& defines);

// Rewrites "0:12(5): error" (Mesa) and "0(12) : error" (NVIDIA) prefixes in a compile
// log to "file.glsl:12:5: error", the file from the line number where it is at least
// kShaderFileLineStride, else from the source string.
std::string mapShaderLog(const std::string& log, const ShaderSource& src);

// Where shaders live: $TERRAMARCH_SHADER_DIR, else an installed binary's
// share/terramarch/shaders, else the source tree's shaders/ (core/data_dir.h).
std::string shaderRoot();

}  // namespace terra
