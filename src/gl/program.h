// GL programs built from resolved shader sources (gl/shader_source.h), cached per
// (shader pair, defines): the caller says which "NAME VALUE" defines a variant has, so
// this layer knows nothing of what they mean. Compile and link failures throw
// InternalError with the driver's log mapped to shader file:line and the defines that
// were in force.
#pragma once

#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace terra {

class ProgramCache {
 public:
  ProgramCache() = default;
  ProgramCache(const ProgramCache&) = delete;
  ProgramCache& operator=(const ProgramCache&) = delete;
  ~ProgramCache();

  // Returns the GL program name; compiles on first use of this key.
  unsigned get(const std::string& vertexPath, const std::string& fragmentPath,
               const std::vector<std::string>& defines = {});
  double lastCompileMs() const { return lastCompileMs_; }
  size_t size() const { return programs_.size(); }

 private:
  std::map<std::tuple<std::string, std::string, std::vector<std::string>>, unsigned> programs_;
  double lastCompileMs_ = 0.0;
};

}  // namespace terra
