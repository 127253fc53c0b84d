// Owning handles for GL object names (textures, buffers, framebuffers, vertex arrays,
// queries, samplers): move-only, deleted with their owner, so no pass keeps lists of raw names to
// free by hand. Each is created with the DSA glCreate* call of its kind.
#pragma once

#include <utility>

#include "gl/gl.h"

namespace terra::gl {

template <typename Traits>
class Handle {
 public:
  Handle() = default;
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      name_ = std::exchange(o.name_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  // A new object in place of the old one; for textures, of the given target.
  template <typename... Args>
  static Handle create(Args... args) {
    Handle h;
    Traits::create(args..., &h.name_);
    return h;
  }
  void reset() {
    if (name_) Traits::destroy(name_);
    name_ = 0;
  }
  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }

 private:
  GLuint name_ = 0;
};

struct TextureTraits {
  static void create(GLenum target, GLuint* n) { glCreateTextures(target, 1, n); }
  static void destroy(GLuint n) { glDeleteTextures(1, &n); }
};
struct BufferTraits {
  static void create(GLuint* n) { glCreateBuffers(1, n); }
  static void destroy(GLuint n) { glDeleteBuffers(1, &n); }
};
struct FramebufferTraits {
  static void create(GLuint* n) { glCreateFramebuffers(1, n); }
  static void destroy(GLuint n) { glDeleteFramebuffers(1, &n); }
};
struct VertexArrayTraits {
  static void create(GLuint* n) { glCreateVertexArrays(1, n); }
  static void destroy(GLuint n) { glDeleteVertexArrays(1, &n); }
};
struct QueryTraits {
  static void create(GLenum target, GLuint* n) { glCreateQueries(target, 1, n); }
  static void destroy(GLuint n) { glDeleteQueries(1, &n); }
};
struct SamplerTraits {
  static void create(GLuint* n) { glCreateSamplers(1, n); }
  static void destroy(GLuint n) { glDeleteSamplers(1, &n); }
};

using Texture = Handle<TextureTraits>;
using Buffer = Handle<BufferTraits>;
using Framebuffer = Handle<FramebufferTraits>;
using VertexArray = Handle<VertexArrayTraits>;
using Query = Handle<QueryTraits>;
using Sampler = Handle<SamplerTraits>;

// Bilinear at level 0, clamped at the edges: how the passes that resample the renderer's
// images (the reprojection, the viewer's display) read them. Bound to their units, it
// overrides the textures' own sampling, and llvmpipe compiles a variant of a program
// for each kind of sampling it meets: through one sampler, a pass meets one.
inline void setLinearClampSampling(GLuint sampler) {
  glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}
inline Sampler makeLinearClampSampler() {
  Sampler s = Sampler::create();
  setLinearClampSampling(s.get());
  return s;
}

// A uniform buffer of fixed size, filled with glNamedBufferSubData.
inline Buffer createUniformBuffer(GLsizeiptr bytes) {
  Buffer b = Buffer::create();
  glNamedBufferStorage(b.get(), bytes, nullptr, GL_DYNAMIC_STORAGE_BIT);
  return b;
}

}  // namespace terra::gl
