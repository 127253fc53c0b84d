// OSMesa backend: Mesa's off-screen rendering into client memory, GL 4.5 core. The
// library is opened at run time so that the binary still runs, on EGL, against a Mesa
// without OSMesa (it was removed in Mesa 25.1).
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdlib>
#include <vector>

#include "core/error.h"
#include "gl/backends.h"

namespace terra::gl_detail {

namespace {

using PfnCreateAttribs = OSMesaContext (*)(const int*, OSMesaContext);
using PfnMakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using PfnDestroy = void (*)(OSMesaContext);
using PfnGetProc = OSMESAproc (*)(const char*);

PfnGetProc gGetProc = nullptr;

GLProc loadProc(const char* name) {
  return reinterpret_cast<GLProc>(gGetProc(name));
}

class OSMesaBackend final : public BackendContext {
 public:
  OSMesaBackend() {
    // TERRAMARCH_OSMESA_LIBRARY names a specific build (e.g. a Mesa of one's own).
    if (const char* own = std::getenv("TERRAMARCH_OSMESA_LIBRARY"); own && *own) {
      lib_ = dlopen(own, RTLD_NOW | RTLD_LOCAL);
    } else {
      for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
        lib_ = dlopen(name, RTLD_NOW | RTLD_LOCAL);
        if (lib_) break;
      }
    }
    if (!lib_)
      throw InternalError("OSMesa backend unavailable: cannot open libOSMesa (try --backend egl)");
    auto create = reinterpret_cast<PfnCreateAttribs>(dlsym(lib_, "OSMesaCreateContextAttribs"));
    makeCurrent_ = reinterpret_cast<PfnMakeCurrent>(dlsym(lib_, "OSMesaMakeCurrent"));
    destroy_ = reinterpret_cast<PfnDestroy>(dlsym(lib_, "OSMesaDestroyContext"));
    gGetProc = reinterpret_cast<PfnGetProc>(dlsym(lib_, "OSMesaGetProcAddress"));
    if (!create || !makeCurrent_ || !destroy_ || !gGetProc)
      throw InternalError("OSMesa backend unavailable: libOSMesa lacks OSMesaCreateContextAttribs");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = create(attribs, nullptr);
    if (!ctx_) throw InternalError("OSMesa could not create a GL 4.5 core context");
    // We render into our own framebuffer objects; the context's buffer is a token.
    buffer_.resize(4 * 4 * 4);
    if (!makeCurrent_(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 4, 4))
      throw InternalError("OSMesaMakeCurrent failed");
  }
  ~OSMesaBackend() override {
    if (ctx_) destroy_(ctx_);
    // The library stays loaded: llvmpipe's threads may still reference it at exit.
  }
  GLProcLoader loader() const override { return &loadProc; }
  std::string description() const override { return "OSMesa"; }

 private:
  void* lib_ = nullptr;
  OSMesaContext ctx_ = nullptr;
  PfnMakeCurrent makeCurrent_ = nullptr;
  PfnDestroy destroy_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<BackendContext> createOSMesa() {
  return std::make_unique<OSMesaBackend>();
}

}  // namespace terra::gl_detail
