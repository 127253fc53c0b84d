// Internal to src/gl: the per-backend context constructors. Kept free of GL headers
// because OSMesa's header drags in the system GL/gl.h, which clashes with glad's.
#pragma once

#include <memory>
#include <string>

namespace terra::gl_detail {

using GLProc = void (*)();
using GLProcLoader = GLProc (*)(const char*);

class BackendContext {
 public:
  virtual ~BackendContext() = default;
  virtual GLProcLoader loader() const = 0;
  virtual std::string description() const = 0;  // e.g. "EGL surfaceless"
};

std::unique_ptr<BackendContext> createOSMesa();  // throws InternalError
std::unique_ptr<BackendContext> createEGL();     // throws InternalError

}  // namespace terra::gl_detail
