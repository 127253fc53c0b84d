#include "gl/shader_source.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/data_dir.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InternalError("cannot read shader file " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "#line N S" for line N of file S. The line number carries the file too
// (S * kShaderFileLineStride + N): Mesa's compiler keeps a #line's line number but
// reports every message against source string 0.
std::string lineDirective(int line, int fileIndex) {
  return "#line " + std::to_string(fileIndex * kShaderFileLineStride + line) + " " +
         std::to_string(fileIndex) + "\n";
}

struct Resolver {
  fs::path root;
  ShaderSource out;
  std::set<std::string> included;
  std::vector<std::string> stack;

  void emit(const std::string& rel, bool isMain) {
    if (included.count(rel)) return;
    for (const auto& s : stack)
      if (s == rel) throw InternalError("shader include cycle through " + rel);
    included.insert(rel);
    stack.push_back(rel);
    const int fileIndex = int(out.files.size());
    out.files.push_back(rel);
    std::istringstream in(readText(root / rel));
    std::string line;
    int lineNo = 0;
    if (!isMain) out.text += lineDirective(1, fileIndex);
    while (std::getline(in, line)) {
      ++lineNo;
      static const std::regex kInclude(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
      static const std::regex kVersion(R"(^\s*#\s*version\b.*$)");
      std::smatch m;
      if (std::regex_match(line, m, kInclude)) {
        emit(m[1].str(), false);
        out.text += lineDirective(lineNo + 1, fileIndex);
      } else if (isMain && std::regex_match(line, kVersion)) {
        out.text += line + "\n";
        for (const auto& d : out.defines) out.text += "#define " + d + "\n";
        out.text += lineDirective(lineNo + 1, fileIndex);
      } else {
        out.text += line + "\n";
      }
    }
    stack.pop_back();
  }
};

}  // namespace

ShaderSource resolveShader(const std::string& root, const std::string& relPath,
                           const std::vector<std::string>& defines) {
  Resolver r;
  r.root = root;
  r.out.defines = defines;
  r.emit(relPath, true);
  return std::move(r.out);
}

std::string mapShaderLog(const std::string& log, const ShaderSource& src) {
  static const std::regex kMesa(R"((\d+):(\d+)\((\d+)\))");
  static const std::regex kNvidia(R"((\d+)\((\d+)\) ?:)");
  std::istringstream in(log);
  std::string line, result;
  // A line number of kShaderFileLineStride or more names its file (lineDirective); below
  // it, the source string does.
  auto place = [&](const std::string& sourceText, const std::string& lineText) {
    unsigned long source = std::stoul(sourceText), lineNo = std::stoul(lineText);
    if (lineNo >= static_cast<unsigned long>(kShaderFileLineStride)) {
      source = lineNo / kShaderFileLineStride;
      lineNo %= kShaderFileLineStride;
    }
    const std::string file =
        source < src.files.size() ? src.files[source] : "<source " + std::to_string(source) + ">";
    return file + ":" + std::to_string(lineNo);
  };
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, kMesa) && m.position(0) == 0) {
      line = place(m[1], m[2]) + ":" + m[3].str() + m.suffix().str();
    } else if (std::regex_search(line, m, kNvidia) && m.position(0) == 0) {
      line = place(m[1], m[2]) + ":" + m.suffix().str();
    }
    result += line + "\n";
  }
  return result;
}

std::string shaderRoot() {
  return dataDirectory("TERRAMARCH_SHADER_DIR", "shaders", TERRAMARCH_SHADER_DIR);
}

}  // namespace terra
