#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "gl/program.h"
#include "render/camera.h"
#include "render/features.h"
#include "render/frame_setup.h"

namespace terra {

using Clock = std::chrono::steady_clock;
static double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

TerrainAsset loadTerrainAsset(const Scene& scene) {
  TerrainAsset a;
  a.heightfield = scene.terrain.heightmap.empty() ? makeFlatHeightfield(2, 2, 0.0f)
                                                  : loadHeightfield(scene.terrain.heightmap);
  a.frame = TerrainFrame::from(scene.terrain, a.heightfield);
  if (scene.render.method == MarchMethod::Cone) {
    ConeMapLoad load = loadOrBakeConeMap(a.heightfield);
    a.cones = std::move(load.map);
    a.coneBakeMs = load.bakeSeconds * 1000.0;
    a.coneFromCache = load.fromCache;
  }
  return a;
}

struct Renderer::Impl {
  GLContext& context;
  ProgramCache programs;
  GLuint heights = 0, cones = 0, ubo = 0, vao = 0, fbo = 0;
  GLuint targets[2] = {0, 0};
  int targetW = 0, targetH = 0;
  const TerrainAsset* terrain = nullptr;
  double uploadMs = 0.0;

  explicit Impl(GLContext& c) : context(c) {
    glCreateVertexArrays(1, &vao);
    glCreateBuffers(1, &ubo);
    glNamedBufferStorage(ubo, sizeof(FrameUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateFramebuffers(1, &fbo);
  }
  ~Impl() {
    glDeleteTextures(1, &heights);
    glDeleteTextures(1, &cones);
    glDeleteTextures(2, targets);
    glDeleteBuffers(1, &ubo);
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
  }

  void ensureTargets(int w, int h) {
    if (w == targetW && h == targetH) return;
    glDeleteTextures(2, targets);
    glCreateTextures(GL_TEXTURE_2D, 2, targets);
    for (int i = 0; i < 2; ++i) {
      glTextureStorage2D(targets[i], 1, GL_RGBA32F, w, h);
      glNamedFramebufferTexture(fbo, GLenum(GL_COLOR_ATTACHMENT0 + i), targets[i], 0);
    }
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(fbo, 2, bufs);
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw InternalError("render target framebuffer is incomplete");
    targetW = w;
    targetH = h;
  }
};

Renderer::Renderer(GLContext& context) : impl_(std::make_unique<Impl>(context)) {}
Renderer::~Renderer() = default;

void Renderer::setTerrain(const TerrainAsset& t) {
  auto t0 = Clock::now();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  const Heightfield& hf = t.heightfield;
  if (hf.width > maxSize || hf.height > maxSize)
    throw InputError(hf.source, "heightmap " + std::to_string(hf.width) + "x" +
                                    std::to_string(hf.height) +
                                    " exceeds the GL texture limit of " + std::to_string(maxSize));
  Impl& m = *impl_;
  glDeleteTextures(1, &m.heights);
  glCreateTextures(GL_TEXTURE_2D, 1, &m.heights);
  // R32F: llvmpipe filters 8-bit unorm in 8-bit fixed point, and the march needs the
  // exact sample values the CPU reference uses.
  glTextureStorage2D(m.heights, 1, GL_R32F, hf.width, hf.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(m.heights, 0, 0, 0, hf.width, hf.height, GL_RED, GL_FLOAT, hf.values.data());
  // Gathered, never filtered by the hardware: the bilinear is done by hand in float.
  glTextureParameteri(m.heights, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(m.heights, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(m.heights, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(m.heights, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  glDeleteTextures(1, &m.cones);
  glCreateTextures(GL_TEXTURE_2D, 1, &m.cones);
  if (t.cones) {
    glTextureStorage2D(m.cones, 1, GL_RG32F, t.cones->width, t.cones->height);
    glTextureSubImage2D(m.cones, 0, 0, 0, t.cones->width, t.cones->height, GL_RG, GL_FLOAT,
                        t.cones->data.data());
  } else {
    const float none[2] = {0.0f, 1e30f};  // ratio 0, apex above everything: never cone-step
    glTextureStorage2D(m.cones, 1, GL_RG32F, 1, 1);
    glTextureSubImage2D(m.cones, 0, 0, 0, 1, 1, GL_RG, GL_FLOAT, none);
  }
  glTextureParameteri(m.cones, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(m.cones, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  m.terrain = &t;
  glFinish();
  m.uploadMs = msSince(t0);
}

RenderOutput Renderer::render(const Scene& scene, const std::function<void(int, int)>& progress) {
  Impl& m = *impl_;
  TM_CHECK_MSG(m.terrain != nullptr, "setTerrain before render");
  const int W = scene.render.width, H = scene.render.height, spp = scene.render.spp;
  const FeatureMask mask = featuresFor(scene);
  GLuint prog = m.programs.get("render/fullscreen.vert", "render/terrain.frag", mask);

  RenderOutput out;
  RenderStats& st = out.stats;
  st.width = W;
  st.height = H;
  st.spp = spp;
  st.backend = backendName(m.context.backend());
  st.glRenderer = m.context.renderer();
  st.glPlatform = m.context.platform();
  st.method = methodName(scene.render.method);
  st.steps = scene.steps();
  st.compileMs = m.programs.lastCompileMs();
  st.uploadMs = m.uploadMs;
  st.defines = featureDefines(mask);

  m.ensureTargets(W, H);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, W, H);
  const float zero[4] = {0, 0, 0, 0};
  glClearNamedFramebufferfv(m.fbo, GL_COLOR, 0, zero);
  glClearNamedFramebufferfv(m.fbo, GL_COLOR, 1, zero);
  glUseProgram(prog);
  glBindVertexArray(m.vao);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, m.ubo);
  glBindTextureUnit(0, m.heights);
  glBindTextureUnit(1, m.cones);
  glEnablei(GL_BLEND, 0);
  glBlendFunci(0, GL_ONE, GL_ONE);
  glDisablei(GL_BLEND, 1);
  glEnable(GL_SCISSOR_TEST);

  const CameraBasis cam = makeCamera(scene.camera);
  const int tile = scene.render.tileSize;
  const int tilesX = (W + tile - 1) / tile, tilesY = (H + tile - 1) / tile;
  const int totalDraws = tilesX * tilesY * spp;
  int draws = 0;

  GLuint query = 0;
  glCreateQueries(GL_TIME_ELAPSED, 1, &query);
  glFinish();
  auto t0 = Clock::now();
  glBeginQuery(GL_TIME_ELAPSED, query);
  for (int s = 0; s < spp; ++s) {
    FrameUniforms u =
        makeFrameUniforms(scene, cam, m.terrain->heightfield, m.terrain->frame, W, H, s);
    glNamedBufferSubData(m.ubo, 0, sizeof u, &u);
    // Only the first, unjittered sample writes the per-pixel record.
    const GLboolean auxMask = s == 0 ? GL_TRUE : GL_FALSE;
    glColorMaski(1, auxMask, auxMask, auxMask, auxMask);
    for (int ty = 0; ty < tilesY; ++ty)
      for (int tx = 0; tx < tilesX; ++tx) {
        glScissor(tx * tile, ty * tile, std::min(tile, W - tx * tile),
                  std::min(tile, H - ty * tile));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        // Finishing each tile keeps the progress bar honest and bounds the work queued.
        glFinish();
        ++draws;
        if (progress) progress(draws, totalDraws);
      }
  }
  glEndQuery(GL_TIME_ELAPSED);
  glFinish();
  st.frameMs = msSince(t0);
  GLuint64 ns = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
  st.gpuQueryMs = double(ns) * 1e-6;
  glDeleteQueries(1, &query);
  glDisable(GL_SCISSOR_TEST);
  glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  // Read back, flipping GL's bottom-up rows to top-down.
  auto readTarget = [&](int attachment, Image& img, int channels) {
    std::vector<float> rgba(size_t(W) * H * 4);
    glNamedFramebufferReadBuffer(m.fbo, GLenum(GL_COLOR_ATTACHMENT0 + attachment));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, rgba.data());
    img.width = W;
    img.height = H;
    img.channels = channels;
    img.pixels.resize(size_t(W) * H * channels);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < channels; ++c)
          img.pixels[(size_t(y) * W + x) * channels + c] =
              rgba[(size_t(H - 1 - y) * W + x) * 4 + c];
  };
  readTarget(0, out.radiance, 3);
  readTarget(1, out.aux, 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  const float inv = 1.0f / float(spp);
  double stepSum = 0.0, stepSumBox = 0.0;
  long inBox = 0;
  for (size_t p = 0; p < size_t(W) * H; ++p) {
    bool bad = false;
    for (int c = 0; c < 3; ++c) {
      float& v = out.radiance.pixels[p * 3 + c];
      v *= inv;
      if (!std::isfinite(v)) bad = true;
    }
    if (bad) ++st.nanPixels;
    const float steps = out.aux.pixels[p * 4 + 1];
    stepSum += steps;
    if (steps > 0.0f) {
      stepSumBox += steps;
      ++inBox;
    }
    st.stepsMax = std::max(st.stepsMax, int(steps));
    if (out.aux.pixels[p * 4 + 2] > 0.5f) ++st.budgetExhausted;
    if (out.aux.pixels[p * 4 + 0] >= 0.0f) ++st.terrainPixels;
  }
  st.stepsMean = stepSum / double(size_t(W) * H);
  st.stepsMeanInBox = inBox ? stepSumBox / double(inBox) : 0.0;
  return out;
}

}  // namespace terra
