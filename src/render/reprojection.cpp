#include "render/reprojection.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "core/clock.h"
#include "core/error.h"
#include "core/ids.h"
#include "gl/gl.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace terra {

namespace {

// The order the pixels of a block are traced in, for each block side. In 2x2 and 3x3 the
// first `side` frames cover every row and column of the block; 4x4 takes the Bayer
// matrix's order, in which each frame's pixel fills the widest gap the ones before left.
constexpr glm::ivec2 kOffsets2[4] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
constexpr glm::ivec2 kOffsets3[9] = {{0, 0}, {1, 2}, {2, 1}, {1, 1}, {2, 0},
                                     {0, 2}, {2, 2}, {0, 1}, {1, 0}};
constexpr glm::ivec2 kOffsets4[16] = {{0, 0}, {2, 2}, {2, 0}, {0, 2}, {1, 1}, {3, 3},
                                      {3, 1}, {1, 3}, {1, 0}, {3, 2}, {3, 0}, {1, 2},
                                      {0, 1}, {2, 3}, {2, 1}, {0, 3}};

// The share of the time left that the rest of a frame's bands must be predicted to take,
// at most, to be traced in one draw.
constexpr double kAtOnceShare = 0.6;

// reproject.frag picks a band's offset by four selects.
static_assert(Reprojection::kBands == 4);

glm::ivec2 blockOffset(int block, int index) {
  switch (block) {
    case 2:
      return kOffsets2[index % 4];
    case 3:
      return kOffsets3[index % 9];
    default:
      return kOffsets4[index % 16];
  }
}

// The textures the constructor draws with: sides that are not powers of two, like a
// frame's.
constexpr glm::ivec2 kWarmUpSize{6, 6};

constexpr GLuint kInputUnits[3] = {ids::kUnitReprojectFresh, ids::kUnitReprojectFreshAux,
                                   ids::kUnitReprojectHistory};

}  // namespace

struct Reprojection::Impl {
  ProgramCache programs;
  GLuint program = 0;
  gl::VertexArray vao = gl::VertexArray::create();
  gl::Framebuffer fbo = gl::Framebuffer::create();
  // Ping-pong: [current] is written from [1 - current]. RGB radiance and, in alpha, the
  // distance of each pixel's surface from that frame's eye (metres; -1 for the sky, -2
  // where the pixel was interpolated, not traced or reprojected).
  // Each has its own size: a frame of a new size (the viewer's resolution scale)
  // reprojects the old one's.
  gl::Texture history[2];
  // Every input is read through it: the history's Catmull-Rom reads are bilinear and
  // clamped, and the fresh quarter's texel fetches do not mind.
  gl::Sampler sampler = gl::makeLinearClampSampler();
  glm::ivec2 size[2]{};
  int current = 0;
  bool haveHistory = false;
  CameraBasis then{};
  // Each band's next turn in its block's order (blockOffset's index), modulo 144, a
  // multiple of every order's length.
  std::array<int, kBands> bandTurn{};
  int block = 0;  // the last frame's
  double lastTraceMs = 0.0;
  double lastTracedFraction = 1.0;
  int nextBand = 0;  // the band a frame that may stop early starts with

  void ensureTarget(int i, glm::ivec2 want) {
    if (size[i] == want) return;
    history[i] = gl::Texture::create(GL_TEXTURE_2D);
    glTextureStorage2D(history[i].get(), 1, GL_RGBA32F, want.x, want.y);
    size[i] = want;
  }
  void bindSampler(GLuint s) {
    for (GLuint unit : kInputUnits) glBindSampler(unit, s);
  }
};

Reprojection::Reprojection() : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.program = m.programs.get("render/fullscreen.vert", "render/reproject.frag");
  // llvmpipe compiles a program's machine code at its first draw, one variant for each
  // kind of texture it reads: its sampling (one sampler here) and whether a side is a
  // power of two. One draw now, of textures whose sides are not (as the frames' are
  // not, nearly always), so that the first moving frames do not wait for it (200 ms
  // each for the two variants that 2x2 textures, sampled each by its own parameters,
  // left to compile).
  m.ensureTarget(0, kWarmUpSize);
  m.ensureTarget(1, kWarmUpSize);
  glNamedFramebufferTexture(m.fbo.get(), GL_COLOR_ATTACHMENT0, m.history[0].get(), 0);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo.get());
  glViewport(0, 0, kWarmUpSize.x, kWarmUpSize.y);
  glUseProgram(m.program);
  glBindVertexArray(m.vao.get());
  for (GLuint unit : kInputUnits) glBindTextureUnit(unit, m.history[1].get());
  m.bindSampler(m.sampler.get());
  glProgramUniform2f(m.program, 9, float(kWarmUpSize.x), float(kWarmUpSize.y));
  glProgramUniform1i(m.program, 10, kMinBlock);
  glProgramUniform2i(m.program, 11, 0, kWarmUpSize.y / kMinBlock);
  glProgramUniform1i(m.program, 16, kWarmUpSize.y / kMinBlock);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  m.bindSampler(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Reprojection::~Reprojection() = default;

glm::ivec2 Reprojection::imageSize(int width, int height, int block) {
  auto powerOfTwo = [](int n) { return (n & (n - 1)) == 0; };
  auto roundUp = [&](int side) {
    int n = std::max(block, (side + block - 1) / block * block);
    while (powerOfTwo(n) || powerOfTwo(n / block)) n += block;
    return n;
  };
  return {roundUp(width), roundUp(height)};
}

void Reprojection::reset() {
  impl_->haveHistory = false;
}

void Reprojection::frame(Renderer& renderer, const Scene& scene, int width, int height, int block,
                         double traceBudgetMs) {
  Impl& m = *impl_;
  TM_CHECK(block >= kMinBlock && block <= kMaxBlock && width % block == 0 && height % block == 0);
  const int write = m.current, read = 1 - m.current;
  // The bands a frame leaves are taken from the history alone: it needs one.
  const bool mayStop = std::isfinite(traceBudgetMs) && m.haveHistory;
  // A new block side starts its own order, so that its first frames cover its rows.
  if (block != m.block) m.bandTurn.fill(0);
  m.block = block;

  const int rows = height / block;
  const int bandRows = (rows + kBands - 1) / kBands;
  const int bands = (rows + bandRows - 1) / bandRows;  // fewer than kBands on a tiny image
  const int firstBand = m.nextBand % bands;
  std::array<glm::ivec2, kBands> offsets{};  // each band's pixel of the block, this frame
  int bandsTraced = 0;
  int rowsTraced = 0;  // from firstBand's first row up, wrapping past the top
  // The next count bands in turn from firstBand: one draw for each run of them whose turn
  // is the same (all of them, unless an earlier frame stopped early), split where they
  // wrap past the top.
  auto traceBands = [&](int count) {
    while (count > 0) {
      const int band = (firstBand + bandsTraced) % bands;
      int run = 1;
      while (run < count && band + run < bands && m.bandTurn[band + run] == m.bandTurn[band]) ++run;
      const glm::ivec2 offset = blockOffset(block, m.bandTurn[band]);
      renderer.renderInterleaved(scene, width, height, block, offset, bandRows, band, band + run,
                                 bandsTraced == 0);
      for (int b = band; b < band + run; ++b) {
        offsets[b] = offset;
        m.bandTurn[b] = (m.bandTurn[b] + 1) % 144;
      }
      bandsTraced += run;
      rowsTraced += std::min(rows, (band + run) * bandRows) - band * bandRows;  // the last is short
      count -= run;
    }
  };
  const auto traceStart = std::chrono::steady_clock::now();
  traceBands(mayStop ? 1 : bands);
  glFinish();  // so that the trace's time is its own (the caller finishes each frame)
  while (bandsTraced < bands) {
    const double elapsed = msSince(traceStart), perBand = elapsed / bandsTraced;
    const int left = bands - bandsTraced;
    // The rest at once only where it would take well under the time left: the bands
    // traced so far may be the cheap ones (the sky, open ground) and the dear ones still
    // to come, and a band at a time keeps the chance to stop.
    if (perBand * left <= kAtOnceShare * (traceBudgetMs - elapsed)) {
      traceBands(left);
    } else if (elapsed + perBand <= traceBudgetMs) {
      traceBands(1);
    } else {
      break;
    }
    glFinish();
  }
  m.lastTraceMs = msSince(traceStart);
  const int rowBegin = firstBand * bandRows;
  m.lastTracedFraction = double(rowsTraced) / rows;
  m.nextBand = (firstBand + bandsTraced) % bands;
  const CameraBasis now = makeCamera(scene.camera);  // the camera the quarter was traced by

  m.ensureTarget(write, {width, height});
  // The history's texture must exist even when there is none (the shader ignores it).
  if (!m.history[read]) m.ensureTarget(read, kWarmUpSize);
  glNamedFramebufferTexture(m.fbo.get(), GL_COLOR_ATTACHMENT0, m.history[write].get(), 0);
  if (glCheckNamedFramebufferStatus(m.fbo.get(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("reprojection framebuffer is incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo.get());
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glUseProgram(m.program);
  glBindVertexArray(m.vao.get());
  glBindTextureUnit(ids::kUnitReprojectFresh, renderer.radianceTexture());
  glBindTextureUnit(ids::kUnitReprojectFreshAux, renderer.auxTexture());
  glBindTextureUnit(ids::kUnitReprojectHistory, m.history[read].get());
  // The cameras as render/frame_setup.cpp gives them to the trace, so that a ray here is
  // the ray traced there.
  const double aspect = double(width) / double(height);
  const glm::ivec2 thenSize = m.size[read];
  auto axes = [&](GLint location, const CameraBasis& c, double widthOverHeight) {
    const glm::vec3 r(c.right), u(c.up), f(c.forward);
    glProgramUniform4f(m.program, location, r.x, r.y, r.z, float(c.tanHalfFovY * widthOverHeight));
    glProgramUniform4f(m.program, location + 1, u.x, u.y, u.z, float(c.tanHalfFovY));
    glProgramUniform3f(m.program, location + 2, f.x, f.y, f.z);
  };
  const CameraBasis& then = m.haveHistory ? m.then : now;
  const glm::vec3 thenEye(then.position - now.position);
  glProgramUniform2iv(m.program, 12, kBands, &offsets[0].x);
  glProgramUniform1i(m.program, 16, bandRows);
  glProgramUniform1i(m.program, 1, m.haveHistory ? 1 : 0);
  axes(2, now, aspect);
  axes(5, then, m.haveHistory ? double(thenSize.x) / double(thenSize.y) : aspect);
  glProgramUniform3f(m.program, 8, thenEye.x, thenEye.y, thenEye.z);
  glProgramUniform2f(m.program, 9, float(width), float(height));
  glProgramUniform1i(m.program, 10, block);
  glProgramUniform2i(m.program, 11, rowBegin, rowsTraced);
  // Unbound after: other passes read these units through their textures' own sampling.
  m.bindSampler(m.sampler.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  m.bindSampler(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  m.current = read;
  m.then = now;
  m.haveHistory = true;
}

double Reprojection::lastTraceMs() const {
  return impl_->lastTraceMs;
}

double Reprojection::lastTracedFraction() const {
  return impl_->lastTracedFraction;
}

unsigned Reprojection::texture() const {
  return impl_->history[1 - impl_->current].get();
}

}  // namespace terra
