#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/hash.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "gl/program.h"
#include "render/camera.h"
#include "render/features.h"
#include "render/frame_setup.h"
#include "sdf/sdf_scene.h"
#include "sky/dfg.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace terra {

using Clock = std::chrono::steady_clock;
static double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void loadTerrainMaterials(const Scene& scene, TerrainAsset& a) {
  a.anisotropy = scene.render.anisotropy;
  for (size_t i = 0; i < 3; ++i) {
    a.materials[i] = Image();
    if (!usesMaterialTextures(scene)) continue;  // a constant albedo needs no textures
    a.materials[i] = readImage(scene.terrain.materialTextures[i]);
    if (a.materials[i].channels < 3)
      throw InputError(scene.terrain.materialTextures[i],
                       "material texture must have RGB channels");
  }
}

TerrainAsset loadTerrainAsset(Scene& scene) {
  TerrainAsset a;
  a.heightfield = scene.terrain.heightmap.empty() ? makeFlatHeightfield(2, 2, 0.0f)
                                                  : loadHeightfield(scene.terrain.heightmap);
  a.frame = TerrainFrame::from(scene.terrain, a.heightfield);
  loadTerrainMaterials(scene, a);
  if (scene.render.method == MarchMethod::Cone) {
    ConeMapLoad load = loadOrBakeConeMap(a.heightfield);
    a.cones = std::move(load.map);
    a.coneBakeMs = load.bakeSeconds * 1000.0;
    a.coneFromCache = load.fromCache;
  }
  placeOnGround(scene, a.heightfield, a.frame);
  return a;
}

// Each uniform block's C++ mirror must have the size the driver's std140 layout gives
// it; a block compiled out by the feature mask is not checked.
void checkUniformBlock(GLuint prog, const char* name, size_t bytes) {
  const GLuint index = glGetUniformBlockIndex(prog, name);
  if (index == GL_INVALID_INDEX) return;
  GLint size = 0;
  glGetActiveUniformBlockiv(prog, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
  TM_CHECK_MSG(size_t(size) == bytes, std::string("uniform block ") + name + " is " +
                                          std::to_string(size) + " bytes in GLSL, " +
                                          std::to_string(bytes) + " in C++");
}

GLuint terrainProgram(ProgramCache& programs, FeatureMask mask) {
  const GLuint prog = programs.get("render/fullscreen.vert", "render/terrain.frag", mask);
  checkUniformBlock(prog, "Frame", sizeof(FrameUniforms));
  checkUniformBlock(prog, "Sky", sizeof(SkyUniforms));
  checkUniformBlock(prog, "Objects", sizeof(ObjectUniforms));
  checkUniformBlock(prog, "Lights", sizeof(LightUniforms));
  return prog;
}

struct Renderer::Impl {
  GLContext& context;
  ProgramCache programs;
  GLuint heights = 0, cones = 0, ubo = 0, vao = 0, fbo = 0;
  GLuint materials[3] = {0, 0, 0};
  GLuint objectUbo = 0, lightUbo = 0;
  GLuint skyUbo = 0, skyCube = 0, skySpecular = 0, dfgLut = 0, prefilterFbo = 0;
  int specularLevels = 1;
  double prefilterMs = 0.0;
  bool prefilterFromCache = false;
  bool haveSky = false;
  GLuint targets[2] = {0, 0};
  int targetW = 0, targetH = 0;
  const TerrainAsset* terrain = nullptr;
  double uploadMs = 0.0;

  explicit Impl(GLContext& c) : context(c) {
    glCreateVertexArrays(1, &vao);
    glCreateBuffers(1, &ubo);
    glNamedBufferStorage(ubo, sizeof(FrameUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateFramebuffers(1, &fbo);
    glCreateFramebuffers(1, &prefilterFbo);
    glCreateBuffers(1, &objectUbo);
    glNamedBufferStorage(objectUbo, sizeof(ObjectUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateBuffers(1, &lightUbo);
    glNamedBufferStorage(lightUbo, sizeof(LightUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateBuffers(1, &skyUbo);
    glNamedBufferStorage(skyUbo, sizeof(SkyUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    // The split-sum DFG table: computed once per process (about 10 ms), bilinear.
    constexpr int kDfgSize = 64;
    std::vector<glm::vec2> lut = computeDfgLut(kDfgSize, 256);
    glCreateTextures(GL_TEXTURE_2D, 1, &dfgLut);
    glTextureStorage2D(dfgLut, 1, GL_RG32F, kDfgSize, kDfgSize);
    glTextureSubImage2D(dfgLut, 0, 0, 0, kDfgSize, kDfgSize, GL_RG, GL_FLOAT, lut.data());
    glTextureParameteri(dfgLut, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(dfgLut, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(dfgLut, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(dfgLut, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  ~Impl() {
    glDeleteTextures(1, &heights);
    glDeleteTextures(1, &cones);
    glDeleteTextures(3, materials);
    glDeleteTextures(2, targets);
    glDeleteBuffers(1, &ubo);
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteFramebuffers(1, &prefilterFbo);
    glDeleteBuffers(1, &skyUbo);
    glDeleteBuffers(1, &objectUbo);
    glDeleteBuffers(1, &lightUbo);
    GLuint tex[3] = {skyCube, skySpecular, dfgLut};
    glDeleteTextures(3, tex);
  }

  void prefilter(const SkyAsset& sky);

  // Binds the terrain program, its inputs and the accumulation targets; clears them
  // when starting a new accumulation.
  void beginPass(GLuint prog, int w, int h, bool clear) {
    ensureTargets(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    if (clear) {
      const float zero[4] = {0, 0, 0, 0};
      glClearNamedFramebufferfv(fbo, GL_COLOR, 0, zero);
      glClearNamedFramebufferfv(fbo, GL_COLOR, 1, zero);
    }
    glUseProgram(prog);
    glBindVertexArray(vao);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo);
    glBindTextureUnit(0, heights);
    glBindTextureUnit(1, cones);
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, skyUbo);
    glBindBufferBase(GL_UNIFORM_BUFFER, 2, objectUbo);
    glBindBufferBase(GL_UNIFORM_BUFFER, 3, lightUbo);
    glBindTextureUnit(2, skyCube);
    glBindTextureUnit(3, skySpecular);
    glBindTextureUnit(4, dfgLut);
    for (int i = 0; i < 3; ++i) glBindTextureUnit(GLuint(5 + i), materials[i]);
    glEnablei(GL_BLEND, 0);
    glBlendFunci(0, GL_ONE, GL_ONE);
    glDisablei(GL_BLEND, 1);
    glEnable(GL_SCISSOR_TEST);
  }

  // One jittered sample of the whole image, tile by tile; afterTile runs after each draw.
  void drawSample(const Scene& scene, const CameraBasis& cam, int w, int h, int sampleIndex,
                  int tile, const std::function<void()>& afterTile) {
    FrameUniforms u =
        makeFrameUniforms(scene, cam, terrain->heightfield, terrain->frame, w, h, sampleIndex);
    glNamedBufferSubData(ubo, 0, sizeof u, &u);
    if (!scene.objects.empty()) {
      const ObjectUniforms objs = makeObjectUniforms(scene, cam);
      glNamedBufferSubData(objectUbo, 0, sizeof objs, &objs);
    }
    if (!scene.lights.empty()) {
      const LightUniforms lights = makeLightUniforms(scene, cam);
      glNamedBufferSubData(lightUbo, 0, sizeof lights, &lights);
    }
    // Only the first, unjittered sample writes the per-pixel record.
    const GLboolean auxMask = sampleIndex == 0 ? GL_TRUE : GL_FALSE;
    glColorMaski(1, auxMask, auxMask, auxMask, auxMask);
    const int tilesX = (w + tile - 1) / tile, tilesY = (h + tile - 1) / tile;
    for (int ty = 0; ty < tilesY; ++ty)
      for (int tx = 0; tx < tilesX; ++tx) {
        glScissor(tx * tile, ty * tile, std::min(tile, w - tx * tile),
                  std::min(tile, h - ty * tile));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        if (afterTile) afterTile();
      }
  }

  void endPass() {
    glDisable(GL_SCISSOR_TEST);
    glDisablei(GL_BLEND, 0);
    glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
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
  // Material textures: sRGB, full mip chain, trilinear, anisotropic up to
  // render.anisotropy. On llvmpipe any anisotropy above 1 costs about 25x in texturing
  // (a 480x270 frame: 0.44 s trilinear, 9.4-11 s at 2x-16x), so 1 is the default there.
  glDeleteTextures(3, m.materials);
  for (int i = 0; i < 3; ++i) m.materials[i] = 0;
  GLfloat maxAniso = 1.0f;
  glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &maxAniso);
  for (int i = 0; i < 3; ++i) {
    const Image& img = t.materials[size_t(i)];
    if (img.width == 0) continue;
    std::vector<float> rgb(size_t(img.width) * img.height * 3);
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = img.pixels[p * img.channels + c];
    int levels = 1;
    while ((std::max(img.width, img.height) >> levels) > 0) ++levels;
    glCreateTextures(GL_TEXTURE_2D, 1, &m.materials[i]);
    glTextureStorage2D(m.materials[i], levels, GL_SRGB8_ALPHA8, img.width, img.height);
    glTextureSubImage2D(m.materials[i], 0, 0, 0, img.width, img.height, GL_RGB, GL_FLOAT,
                        rgb.data());
    glGenerateTextureMipmap(m.materials[i]);
    glTextureParameteri(m.materials[i], GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(m.materials[i], GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(m.materials[i], GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(m.materials[i], GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTextureParameterf(m.materials[i], GL_TEXTURE_MAX_ANISOTROPY,
                        std::min(maxAniso, float(t.anisotropy)));
  }
  m.terrain = &t;
  glFinish();
  m.uploadMs = msSince(t0);
}

namespace {

// Seamless filtering makes wrap modes irrelevant by the spec; clamping anyway keeps a
// driver without it from wrapping to the opposite side of a face.
void clampToEdge(GLuint tex) {
  glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

constexpr int kSpecularSize = 128;      // face edge of the prefiltered chain, mip 0
constexpr int kPrefilterSamples = 128;  // GGX samples per texel
constexpr uint32_t kPrefilterVersion = 1;

int mipCount(int size) {
  int n = 1;
  while ((size >> n) > 0) ++n;
  return n;
}

std::string prefilterCachePath(uint64_t hash) {
  return (std::filesystem::path(cacheDirectory()) /
          ("sky-ggx-v" + std::to_string(kPrefilterVersion) + "-" + std::to_string(kSpecularSize) +
           "-" + std::to_string(kPrefilterSamples) + "-" + hex64(hash) + ".bin"))
      .string();
}

}  // namespace

void Renderer::Impl::prefilter(const SkyAsset& sky) {
  auto t0 = Clock::now();
  const int size = std::min(kSpecularSize, sky.cube.size);
  // Down to 4x4 faces: below that the GGX lobe of roughness 1 is wider than a texel anyway.
  specularLevels = std::max(1, mipCount(size) - 2);
  glDeleteTextures(1, &skySpecular);
  glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &skySpecular);
  glTextureStorage2D(skySpecular, specularLevels, GL_RGBA16F, size, size);
  glTextureParameteri(skySpecular, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(skySpecular, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  clampToEdge(skySpecular);

  // The cache holds every level of every face, RGBA half floats as GL returns them.
  const std::string cachePath = prefilterCachePath(sky.hash ^ uint64_t(size));
  size_t total = 0;
  for (int l = 0; l < specularLevels; ++l) total += size_t(size >> l) * (size >> l) * 6 * 4;
  std::vector<uint16_t> data(total);
  {
    std::ifstream in(cachePath, std::ios::binary);
    if (in && in.read(reinterpret_cast<char*>(data.data()), std::streamsize(total * 2))) {
      size_t off = 0;
      for (int l = 0; l < specularLevels; ++l) {
        const int s = size >> l;
        glTextureSubImage3D(skySpecular, l, 0, 0, 0, s, s, 6, GL_RGBA, GL_HALF_FLOAT,
                            data.data() + off);
        off += size_t(s) * s * 6 * 4;
      }
      prefilterFromCache = true;
      prefilterMs = msSince(t0);
      return;
    }
  }
  GLuint prog = programs.get("render/fullscreen.vert", "sky/prefilter.frag", 0);
  glUseProgram(prog);
  glBindVertexArray(vao);
  glBindTextureUnit(0, skyCube);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, prefilterFbo);
  glProgramUniform1f(prog, 2, float(sky.cube.size));
  for (int l = 0; l < specularLevels; ++l) {
    const int s = size >> l;
    const float roughness = specularLevels > 1 ? float(l) / float(specularLevels - 1) : 0.0f;
    glViewport(0, 0, s, s);
    glProgramUniform1f(prog, 1, roughness);
    glProgramUniform1i(prog, 3, l == 0 ? 1 : kPrefilterSamples);
    glProgramUniform1f(prog, 4, float(s));
    for (int face = 0; face < 6; ++face) {
      glNamedFramebufferTextureLayer(prefilterFbo, GL_COLOR_ATTACHMENT0, skySpecular, l, face);
      glNamedFramebufferDrawBuffer(prefilterFbo, GL_COLOR_ATTACHMENT0);
      glProgramUniform1i(prog, 0, face);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glFinish();
  prefilterFromCache = false;
  prefilterMs = msSince(t0);
  // Store for next time; a cache that cannot be written only costs time.
  size_t off = 0;
  for (int l = 0; l < specularLevels; ++l) {
    const int s = size >> l;
    const size_t n = size_t(s) * s * 6 * 4;
    glGetTextureImage(skySpecular, l, GL_RGBA, GL_HALF_FLOAT, GLsizei(n * 2), data.data() + off);
    off += n;
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(cachePath).parent_path(), ec);
  const std::string tmp = cachePath + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(total * 2));
  }
  std::filesystem::rename(tmp, cachePath, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

void Renderer::setSky(const SkyAsset& sky, const Scene& scene) {
  Impl& m = *impl_;
  const int size = sky.cube.size;
  TM_CHECK(size > 0);
  GLint maxCube = 0;
  glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &maxCube);
  if (size > maxCube)
    throw InputError(sky.source, "sky faces of " + std::to_string(size) +
                                     " pixels exceed the GL limit of " + std::to_string(maxCube));
  glDeleteTextures(1, &m.skyCube);
  glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &m.skyCube);
  glTextureStorage2D(m.skyCube, mipCount(size), GL_RGBA16F, size, size);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // All six faces in one RGBA upload.
  std::vector<float> rgba(size_t(size) * size * 6 * 4, 1.0f);
  for (int face = 0; face < 6; ++face) {
    const auto& px = sky.cube.faces[size_t(face)].pixels;
    float* dst = rgba.data() + size_t(face) * size * size * 4;
    for (size_t i = 0; i < size_t(size) * size; ++i)
      for (int c = 0; c < 3; ++c) dst[i * 4 + c] = px[i * 3 + c];
  }
  glTextureSubImage3D(m.skyCube, 0, 0, 0, 0, size, size, 6, GL_RGBA, GL_FLOAT, rgba.data());
  glGenerateTextureMipmap(m.skyCube);
  glTextureParameteri(m.skyCube, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(m.skyCube, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  clampToEdge(m.skyCube);
  // Anisotropic where the driver does it right. Not on llvmpipe (Mesa 22.3): its
  // anisotropic filter takes the implicit derivatives even under textureLod, and across
  // a cube edge they jump from one face's coordinates to another's, which draws a dotted
  // line along every edge. A sky seen from inside is never at a grazing angle, so
  // trilinear loses little there.
  if (m.context.renderer().find("llvmpipe") == std::string::npos) {
    GLfloat maxAniso = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &maxAniso);
    glTextureParameterf(m.skyCube, GL_TEXTURE_MAX_ANISOTROPY, std::min(maxAniso, 16.0f));
  }
  m.prefilter(sky);
  SkyUniforms u{};
  const auto sh = shShaderCoefficients(sky.sh);
  for (int i = 0; i < 9; ++i) u.sh[i] = sh[size_t(i)];
  u.params = glm::vec4(float(scene.sky.intensity), sky.drawSunDisc ? 1.0f : 0.0f,
                       float(m.specularLevels), 0.0f);
  const double a = glm::radians(scene.sky.rotationDeg);
  u.rotation = glm::vec4(float(std::cos(a)), float(std::sin(a)), 0.0f, 0.0f);
  glNamedBufferSubData(m.skyUbo, 0, sizeof u, &u);
  m.haveSky = true;
}

void Renderer::renderSample(const Scene& scene, int width, int height, int sampleIndex) {
  Impl& m = *impl_;
  TM_CHECK_MSG(m.terrain != nullptr && m.haveSky, "setTerrain and setSky before renderSample");
  GLuint prog = terrainProgram(m.programs, featuresFor(scene));
  m.beginPass(prog, width, height, sampleIndex == 0);
  m.drawSample(scene, makeCamera(scene.camera), width, height, sampleIndex, std::max(width, height),
               {});
  m.endPass();
}

unsigned Renderer::radianceTexture() const {
  return impl_->targets[0];
}

double Renderer::lastCompileMs() const {
  return impl_->programs.lastCompileMs();
}

double Renderer::skyPrefilterMs() const {
  return impl_->prefilterMs;
}
bool Renderer::skyPrefilterFromCache() const {
  return impl_->prefilterFromCache;
}

RenderOutput Renderer::render(const Scene& scene, const std::function<void(int, int)>& progress) {
  Impl& m = *impl_;
  TM_CHECK_MSG(m.terrain != nullptr, "setTerrain before render");
  TM_CHECK_MSG(m.haveSky, "setSky before render");
  const int W = scene.render.width, H = scene.render.height, spp = scene.render.spp;
  const FeatureMask mask = featuresFor(scene);
  TM_CHECK_MSG(!(mask & kFeatureMaterialTextures) || m.materials[0] != 0,
               "the scene uses material textures that the terrain asset did not load");
  GLuint prog = terrainProgram(m.programs, mask);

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
  st.skyPrefilterMs = m.prefilterMs;
  st.skyPrefilterFromCache = m.prefilterFromCache;
  st.defines = featureDefines(mask);

  m.beginPass(prog, W, H, true);
  const CameraBasis cam = makeCamera(scene.camera);
  {
    // llvmpipe compiles a program's machine code at its first draw in each state (the
    // aux output's write mask differs between sample 0 and the rest), which can take
    // seconds. One-pixel draws in both states move that out of frameMs.
    auto tw = Clock::now();
    for (int s = 0; s < 2; ++s) m.drawSample(scene, cam, 1, 1, s, 1, {});
    glFinish();
    st.warmupMs = msSince(tw);
    m.beginPass(prog, W, H, true);
  }
  const int tile = scene.render.tileSize;
  const int totalDraws = ((W + tile - 1) / tile) * ((H + tile - 1) / tile) * spp;
  int draws = 0;

  GLuint query = 0;
  glCreateQueries(GL_TIME_ELAPSED, 1, &query);
  glFinish();
  auto t0 = Clock::now();
  glBeginQuery(GL_TIME_ELAPSED, query);
  for (int s = 0; s < spp; ++s)
    m.drawSample(scene, cam, W, H, s, tile, [&] {
      // Finishing each tile keeps the progress bar honest and bounds the work queued.
      glFinish();
      ++draws;
      if (progress) progress(draws, totalDraws);
    });
  glEndQuery(GL_TIME_ELAPSED);
  glFinish();
  st.frameMs = msSince(t0);
  GLuint64 ns = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
  st.gpuQueryMs = double(ns) * 1e-6;
  glDeleteQueries(1, &query);

  // Read back, flipping GL's bottom-up rows to top-down.
  auto readTarget = [&](int attachment, Image& img, int channels) {
    std::vector<float> rgba(size_t(W) * H * 4);
    glNamedFramebufferReadBuffer(m.fbo, GLenum(GL_COLOR_ATTACHMENT0 + attachment));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, rgba.data());
    img = makeImage(W, H, channels);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < channels; ++c)
          img.pixels[(size_t(y) * W + x) * channels + c] =
              rgba[(size_t(H - 1 - y) * W + x) * 4 + c];
  };
  readTarget(0, out.radiance, 3);
  readTarget(1, out.aux, 4);
  m.endPass();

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
