// GL programs built from resolved shader sources, cached per (shader pair, feature
// mask). Compile and link failures throw InternalError with the driver's log mapped to
// shader file:line and the defines that were in force.
#pragma once

#include <map>
#include <string>
#include <tuple>

#include "render/features.h"

namespace terra {

class ProgramCache {
 public:
  ProgramCache() = default;
  ProgramCache(const ProgramCache&) = delete;
  ProgramCache& operator=(const ProgramCache&) = delete;
  ~ProgramCache();

  // Returns the GL program name; compiles on first use of this key.
  unsigned get(const std::string& vertexPath, const std::string& fragmentPath, FeatureMask mask);
  double lastCompileMs() const { return lastCompileMs_; }
  size_t size() const { return programs_.size(); }

 private:
  std::map<std::tuple<std::string, std::string, FeatureMask>, unsigned> programs_;
  double lastCompileMs_ = 0.0;
};

}  // namespace terra
