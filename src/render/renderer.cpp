#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

#include <glm/gtc/packing.hpp>

#include "core/clock.h"
#include "core/error.h"
#include "core/ids.h"
#include "core/mip_chain.h"
#include "core/parallel.h"
#include "core/tonemap.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "render/adaptive.h"
#include "render/camera.h"
#include "render/features.h"
#include "render/frame_setup.h"
#include "scene/enums.h"
#include "sky/clouds.h"
#include "sky/dfg.h"
#include "sky/specular_cache.h"
#include "terrain/masks.h"
#include "terrain/scatter.h"
#include "terrain/sun_shadow.h"

namespace terra {

namespace {

using Clock = std::chrono::steady_clock;

// Skies with faces up to this size are uploaded smoothed at twice it (setSky). Larger
// ones are left: at 256 the smoothing would cost 0.15-0.25 s a render, and a texel
// spans half the pixels.
constexpr int kSmoothedSkyMaxFace = 128;

// Seamless filtering makes wrap modes irrelevant by the spec; clamping anyway keeps a
// driver without it from wrapping to the opposite side of a face.
void clampToEdge(GLuint tex) {
  glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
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

// A cone map as an RG32F texture, fetched exactly; without one, a single texel whose
// apex is above everything, so that no cone step is ever taken.
gl::Texture coneTexture(const std::optional<ConeMap>& map) {
  gl::Texture tex = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint name = tex.get();
  if (map) {
    glTextureStorage2D(name, 1, GL_RG32F, map->width, map->height);
    glTextureSubImage2D(name, 0, 0, 0, map->width, map->height, GL_RG, GL_FLOAT, map->data.data());
  } else {
    const float none[2] = {0.0f, 1e30f};
    glTextureStorage2D(name, 1, GL_RG32F, 1, 1);
    glTextureSubImage2D(name, 0, 0, 0, 1, 1, GL_RG, GL_FLOAT, none);
  }
  glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return tex;
}

// The GL pixel format of a float image's channels.
GLenum floatFormat(int channels) {
  TM_CHECK(channels >= 1 && channels <= 4);
  const GLenum formats[4] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
  return formats[channels - 1];
}

// A 2D array of kMaxScatterLayers layers of width x height float texels (channels a
// texel), fetched exactly, its first `layers` layers from texels (layer after layer).
// Always that many layers, so that the program's sampler never meets another kind of
// texture (llvmpipe compiles a variant for each).
gl::Texture fetchedLayerArray(int width, int height, int channels, int layers,
                              const std::vector<float>& texels) {
  TM_CHECK(texels.size() == size_t(width) * height * channels * layers &&
           layers <= ids::kMaxScatterLayers);
  const GLenum formats[4] = {GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F};
  gl::Texture tex = gl::Texture::create(GL_TEXTURE_2D_ARRAY);
  const GLuint name = tex.get();
  glTextureStorage3D(name, 1, formats[channels - 1], width, height, ids::kMaxScatterLayers);
  glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(name, 0, 0, 0, 0, width, height, layers, floatFormat(channels), GL_FLOAT,
                      texels.data());
  return tex;
}

// Uploads a width x height image of channels floats a texel, and the levels below it
// (core/mip_chain.h mipLevelsBelow), as a full chain of a 2D texture, or of cube face
// `face` (0-5, GL's order) of a cube map. Level 0 goes up from pixels, not a copy.
void uploadWithMips(GLuint tex, const float* pixels, int width, int height, int channels,
                    int face = -1) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  const GLenum format = floatFormat(channels);
  auto upload = [&](int level, int w, int h, const float* data) {
    if (face < 0)
      glTextureSubImage2D(tex, level, 0, 0, w, h, format, GL_FLOAT, data);
    else
      glTextureSubImage3D(tex, level, 0, 0, face, w, h, 1, format, GL_FLOAT, data);
  };
  upload(0, width, height, pixels);
  const std::vector<Image> below = mipLevelsBelow(pixels, width, height, channels);
  for (size_t l = 0; l < below.size(); ++l)
    upload(int(l + 1), below[l].width, below[l].height, below[l].pixels.data());
}

// An sRGB-encoded image as an sRGB texture with a full mip chain (core/mip_chain.h
// srgb8MipChain), trilinear, anisotropic up to anisotropy; a grey image is spread to
// RGB. Empty for an empty image.
gl::Texture srgbMipmapped(const Image& img, GLenum wrap, float anisotropy) {
  if (img.width == 0) return {};
  const std::vector<Srgb8Level> chain = srgb8MipChain(img);
  gl::Texture texture = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint tex = texture.get();
  glTextureStorage2D(tex, GLsizei(chain.size()), GL_SRGB8_ALPHA8, img.width, img.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (size_t level = 0; level < chain.size(); ++level)
    glTextureSubImage2D(tex, GLint(level), 0, 0, chain[level].width, chain[level].height, GL_RGBA,
                        GL_UNSIGNED_BYTE, chain[level].rgba.data());
  glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GLint(wrap));
  glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GLint(wrap));
  glTextureParameterf(tex, GL_TEXTURE_MAX_ANISOTROPY, anisotropy);
  return texture;
}

// Storage for channels (2 or 3) numbers per heightfield sample as half floats with a
// full mip chain, trilinear and clamped: the shading reads them by the pixel's
// footprint. Its levels go up later (uploadSampleLevels).
gl::Texture perSampleTexture(int width, int height, int channels) {
  TM_CHECK(channels == 2 || channels == 3);
  gl::Texture texture = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint tex = texture.get();
  glTextureStorage2D(tex, mipLevelCount(std::max(width, height)),
                     channels == 3 ? GL_RGB16F : GL_RG16F, width, height);
  glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

// Per-sample vectors (glm::vec2 or vec3) as a half-float texture's levels, made off the
// GL thread: the levels below the first are averaged on the CPU (core/mip_chain.h) and
// every level is packed to halves there (rounding to nearest even, as the driver's own
// conversion does), so the driver copies rather than converts, and at 8193^2 the masks
// wait as 0.4 GB of halves rather than 0.8 GB of floats.
struct SampleLevels {
  int channels = 0;
  std::vector<glm::ivec2> sizes;
  std::vector<std::vector<uint16_t>> halves;
};

std::vector<uint16_t> toHalves(const float* values, size_t count) {
  std::vector<uint16_t> out(count);
  constexpr size_t kRow = 1 << 16;
  parallelRows(int((count + kRow - 1) / kRow), [&](int r) {
    for (size_t i = size_t(r) * kRow; i < std::min(count, size_t(r + 1) * kRow); ++i)
      out[i] = uint16_t(glm::packHalf1x16(values[i]));
  });
  return out;
}

template <typename Vec>
SampleLevels perSampleLevels(int width, int height, std::vector<Vec> values) {
  static_assert(sizeof(Vec) == Vec::length() * sizeof(float), "vectors of packed floats");
  TM_CHECK(values.size() == size_t(width) * height);
  SampleLevels s;
  s.channels = Vec::length();
  const float* level0 = reinterpret_cast<const float*>(values.data());
  std::vector<Image> below = mipLevelsBelow(level0, width, height, s.channels);
  s.sizes.push_back({width, height});
  s.halves.push_back(toHalves(level0, values.size() * size_t(s.channels)));
  values = {};
  for (Image& level : below) {
    s.sizes.push_back({level.width, level.height});
    s.halves.push_back(toHalves(level.pixels.data(), level.pixels.size()));
    level = {};
  }
  return s;
}

void uploadSampleLevels(GLuint tex, const SampleLevels& s) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  for (size_t l = 0; l < s.sizes.size(); ++l)
    glTextureSubImage2D(tex, GLint(l), 0, 0, s.sizes[l].x, s.sizes[l].y, floatFormat(s.channels),
                        GL_HALF_FLOAT, s.halves[l].data());
}

// The terrain pass's program for one feature mask, with its defines (computed once).
struct TerrainProgram {
  GLuint program = 0;
  FeatureMask mask = 0;  // what it was compiled with (featureDefines)
  std::vector<std::string> defines;
};

}  // namespace

struct Renderer::Impl {
  GLContext& context;
  ProgramCache programs;
  std::map<FeatureMask, TerrainProgram> terrainPrograms;
  gl::Texture heights, cones, relaxedCones, maxMip;
  gl::Texture materials[3];
  gl::Texture colourMap, slopes, masks;
  // Textures whose levels a worker thread is still computing (setTerrain): their storage
  // and sampling are final, so the driver can compile the terrain program against them
  // on this thread meanwhile (a warm-up draw, about 0.5 s of JIT on llvmpipe, reads no
  // texel that matters); the levels go up before the first draw that is kept.
  struct PendingLevels {
    GLuint texture = 0;
    std::future<SampleLevels> levels;
  };
  std::vector<PendingLevels> pendingLevels;
  // The sun's shadow height map (terrain/sun_shadow.h), baked on first use and again
  // whenever the sun's direction is not the one it was baked for (sunShadowFor).
  gl::Texture sunShadow;
  glm::dvec3 sunShadowFor{0.0};
  double sunShadowMs = 0.0;  // its last bake and upload
  // The clouds' shadow on the ground (sky/clouds.h), baked again whenever what it depends
  // on (the sun, the layer, the square it covers) is not what it was baked for.
  gl::Texture cloudShadow;
  using CloudShadowKey =
      std::array<double, 8 + std::tuple_size_v<decltype(CloudsDesc{}.shapeKey())>>;
  CloudShadowKey cloudShadowFor{};
  double cloudShadowMs = 0.0;  // its last bake and upload
  // The trees of every cell (terrain/scatter.h ScatterTable), baked again whenever the
  // terrain or what its layers put on it is not what it was baked for.
  gl::Texture scatterTable, scatterBlocks;
  std::vector<double> scatterTableFor;
  double scatterTableMs = 0.0;  // its last bake and upload
  gl::Buffer frameUbo = gl::createUniformBuffer(sizeof(FrameUniforms));
  gl::Buffer objectUbo = gl::createUniformBuffer(sizeof(ObjectUniforms));
  gl::Buffer lightUbo = gl::createUniformBuffer(sizeof(LightUniforms));
  gl::Buffer skyUbo = gl::createUniformBuffer(sizeof(SkyUniforms));
  gl::VertexArray vao = gl::VertexArray::create();
  gl::Framebuffer fbo = gl::Framebuffer::create();
  gl::Framebuffer prefilterFbo = gl::Framebuffer::create();
  gl::Texture skyCube, skySpecular, dfgLut;
  int skyCubeSize = 0;  // the uploaded cube's faces: the sky's, or twice it (setSky)
  int specularLevels = 1;
  double prefilterMs = 0.0;
  bool prefilterFromCache = false;
  bool haveSky = false;
  // The radiance sum; the centre ray's record (render_stats.h kAux*); the AOVs' normal
  // and albedo (RenderOutput); the edge signal of adaptive sampling (terrain.frag). A
  // target that no program draws to is never cleared, so its pages are never touched.
  static constexpr int kTargetCount = 5, kTargetEdgeSignal = 4;
  gl::Texture targets[kTargetCount];
  int targetW = 0, targetH = 0;
  // The set of targets of the size before (the viewer alternates between its moving
  // frames' quarter size and its still refinement's full size): kept, so that a switch
  // reattaches rather than allocates and faults in new RGBA32F images (a 64 ms first
  // tile at 960x540 after every stop).
  gl::Texture spareTargets[kTargetCount];
  int spareW = 0, spareH = 0;
  const TerrainAsset* terrain = nullptr;
  double uploadMs = 0.0;
  double lastCompileMs = 0.0;  // of the last terrainProgram call; 0 when it was cached

  explicit Impl(GLContext& c) : context(c) {
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    // The split-sum DFG table: computed once per process (about 10 ms), bilinear.
    constexpr int kDfgSize = 64;
    std::vector<glm::vec2> lut = computeDfgLut(kDfgSize, 256);
    dfgLut = gl::Texture::create(GL_TEXTURE_2D);
    glTextureStorage2D(dfgLut.get(), 1, GL_RG32F, kDfgSize, kDfgSize);
    glTextureSubImage2D(dfgLut.get(), 0, 0, 0, kDfgSize, kDfgSize, GL_RG, GL_FLOAT, lut.data());
    glTextureParameteri(dfgLut.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(dfgLut.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(dfgLut.get(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(dfgLut.get(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  const TerrainProgram& terrainProgram(FeatureMask mask) {
    auto it = terrainPrograms.find(mask);
    if (it == terrainPrograms.end()) {
      TerrainProgram p;
      p.mask = mask;
      p.defines = featureDefines(mask);
      p.program = programs.get("render/fullscreen.vert", "render/terrain.frag", p.defines);
      checkUniformBlock(p.program, "Frame", sizeof(FrameUniforms));
      checkUniformBlock(p.program, "Sky", sizeof(SkyUniforms));
      checkUniformBlock(p.program, "Objects", sizeof(ObjectUniforms));
      checkUniformBlock(p.program, "Lights", sizeof(LightUniforms));
      it = terrainPrograms.emplace(mask, std::move(p)).first;
      lastCompileMs = programs.lastCompileMs();
    } else {
      lastCompileMs = 0.0;
    }
    return it->second;
  }

  void prefilter(const SkyAsset& sky);

  void ensureSunShadow(const Scene& scene) {
    const glm::dvec3 toSun = glm::normalize(scene.sun.direction);
    if (sunShadow && toSun == sunShadowFor) return;
    const auto t0 = Clock::now();
    const Heightfield& hf = terrain->heightfield;
    const SunShadowMap map = bakeSunShadowMap(hf, terrain->frame, toSun);
    if (!sunShadow) {
      sunShadow = gl::Texture::create(GL_TEXTURE_2D);
      // Gathered and interpolated by hand, as the heights are.
      glTextureStorage2D(sunShadow.get(), 1, GL_R32F, hf.width, hf.height);
      glTextureParameteri(sunShadow.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTextureParameteri(sunShadow.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTextureParameteri(sunShadow.get(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTextureParameteri(sunShadow.get(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(sunShadow.get(), 0, 0, 0, hf.width, hf.height, GL_RED, GL_FLOAT,
                        map.values.data());
    sunShadowFor = toSun;
    sunShadowMs = msSince(t0);
  }

  void ensureScatterTable(const Scene& scene) {
    std::vector<double> key;
    const TerrainDesc& t = scene.terrain;
    for (const ScatterLayerDesc& l : t.scatter)
      key.insert(key.end(),
                 {double(int(l.kind)), l.spacingMetres, l.density, l.heightMetres, l.crownWidth(),
                  l.variation, double(l.seed), l.maxSlope, l.altitudeMetres.x, l.altitudeMetres.y});
    key.insert(key.end(), {t.waterLevelMetres ? 1.0 : 0.0, t.waterLevelMetres.value_or(0.0)});
    if (scatterTable && key == scatterTableFor) return;
    const auto t0 = Clock::now();
    const ScatterTable table = bakeScatterTable(t, terrain->heightfield, terrain->frame);
    const int layers = int(t.scatter.size());
    scatterTable = fetchedLayerArray(table.size.x, table.size.y, 4, layers, table.texels);
    scatterBlocks =
        fetchedLayerArray(table.blockSize.x, table.blockSize.y, 1, layers, table.blockTops);
    scatterTableFor = key;
    scatterTableMs = msSince(t0);
  }

  void ensureCloudShadow(const Scene& scene) {
    const CloudShadowSquare sq = cloudShadowSquare(scene, terrain->frame);
    const CloudsDesc& c = scene.sky.clouds;
    const glm::dvec3 toSun = glm::normalize(scene.sun.direction);
    CloudShadowKey key = {toSun.x,     toSun.y,     toSun.z,       scene.sky.rotationDeg,
                          sq.centre.x, sq.centre.y, sq.sideMetres, double(sq.texels)};
    std::ranges::copy(c.shapeKey(), key.begin() + 8);
    if (cloudShadow && key == cloudShadowFor) return;
    const auto t0 = Clock::now();
    const CloudShadowMap map =
        bakeCloudShadowMap(c, toSun, scene.sky.rotationDeg, sq.centre, sq.sideMetres, sq.texels);
    // Mipmapped and filtered by footprint (sky/cloud_shadow.glsl); the last level, the
    // layer's mean, stands for the ground beyond the square.
    cloudShadow = gl::Texture::create(GL_TEXTURE_2D);
    const GLuint tex = cloudShadow.get();
    TM_CHECK(map.transmittance.size() == size_t(map.size) * map.size);
    glTextureStorage2D(tex, mipLevelCount(map.size), GL_R32F, map.size, map.size);
    uploadWithMips(tex, map.transmittance.data(), map.size, map.size, 1);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    cloudShadowFor = key;
    cloudShadowMs = msSince(t0);
  }

  // The viewer's program: its progressive samples take every pixel (adaptive sampling
  // is render()'s alone).
  const TerrainProgram& interactiveProgram(const Scene& scene) {
    TM_CHECK_MSG(terrain != nullptr && haveSky, "setTerrain and setSky before renderSample");
    return terrainProgram(programFeatures(scene) & ~FeatureMask(kFeatureAdaptive));
  }

  // Waits for the pending levels and uploads them; their time counts as upload time.
  void finishPendingUploads() {
    if (pendingLevels.empty()) return;
    const auto t0 = Clock::now();
    std::vector<PendingLevels> pending = std::move(pendingLevels);
    pendingLevels.clear();
    for (PendingLevels& p : pending) uploadSampleLevels(p.texture, p.levels.get());
    uploadMs += msSince(t0);
  }

  // Binds the terrain program, its inputs and the accumulation targets; clears them
  // when starting a new accumulation. warmUp: the pass only compiles (warmUpDraws), so
  // the pending levels may wait.
  void beginPass(const TerrainProgram& prog, const Scene& scene, int w, int h, bool clear,
                 bool warmUp = false) {
    if (!warmUp) finishPendingUploads();
    const MarchMethod method = scene.render.method;
    const FeatureMask features = featuresFor(scene);
    if (features & kFeatureShadowMap) ensureSunShadow(scene);
    if (features & kFeatureCloudShadows) ensureCloudShadow(scene);
    if (features & kFeatureScatterTable) ensureScatterTable(scene);
    ensureTargets(w, h);
    const int drawBuffers = setDrawBuffers(prog.mask);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.get());
    glViewport(0, 0, w, h);
    if (clear) {
      // A buffer that is GL_NONE ignores its clear.
      const float zero[4] = {0, 0, 0, 0};
      for (int buffer = 0; buffer < drawBuffers; ++buffer)
        glClearNamedFramebufferfv(fbo.get(), GL_COLOR, buffer, zero);
    }
    glUseProgram(prog.program);
    glBindVertexArray(vao.get());
    glBindBufferBase(GL_UNIFORM_BUFFER, ids::kBindingFrame, frameUbo.get());
    glBindBufferBase(GL_UNIFORM_BUFFER, ids::kBindingSky, skyUbo.get());
    glBindBufferBase(GL_UNIFORM_BUFFER, ids::kBindingObjects, objectUbo.get());
    glBindBufferBase(GL_UNIFORM_BUFFER, ids::kBindingLights, lightUbo.get());
    glBindTextureUnit(ids::kUnitHeights, heights.get());
    const bool relaxed = method == MarchMethod::Relaxed || method == MarchMethod::RelaxedBinary;
    glBindTextureUnit(ids::kUnitCones, relaxed ? relaxedCones.get() : cones.get());
    glBindTextureUnit(ids::kUnitMaxMip, maxMip.get());
    glBindTextureUnit(ids::kUnitSkyCube, skyCube.get());
    glBindTextureUnit(ids::kUnitSkySpecular, skySpecular.get());
    glBindTextureUnit(ids::kUnitDfg, dfgLut.get());
    for (int i = 0; i < 3; ++i) glBindTextureUnit(GLuint(ids::kUnitRock + i), materials[i].get());
    glBindTextureUnit(ids::kUnitColourMap, colourMap.get());
    glBindTextureUnit(ids::kUnitSlopes, slopes.get());
    glBindTextureUnit(ids::kUnitMasks, masks.get());
    glBindTextureUnit(ids::kUnitSunShadow, sunShadow.get());
    glBindTextureUnit(ids::kUnitCloudShadow, cloudShadow.get());
    glBindTextureUnit(ids::kUnitScatterTable, scatterTable.get());
    glBindTextureUnit(ids::kUnitScatterBlocks, scatterBlocks.get());
    // The radiance sums the samples. The per-pixel record and the AOVs are the first
    // sample's: drawSample sets the blend constant to 1 for it and 0 after, so a later
    // sample keeps what is there (src * 0 + dst * 1, exact for the finite values the
    // shader writes). A constant, not a write mask: the mask is part of llvmpipe's
    // program state, and a second state would be a second JIT (0.5 s) at every start.
    glEnablei(GL_BLEND, 0);
    glBlendFunci(0, GL_ONE, GL_ONE);
    for (GLuint target = 1; target < GLuint(kTargetCount); ++target) {
      glEnablei(GL_BLEND, target);
      glBlendFunci(target, GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    }
    glEnable(GL_SCISSOR_TEST);
  }

  // One jittered sample of the whole image, tile by tile; afterTile runs after each draw.
  // With an adaptive sampler, tiles whose pixels have all stopped are not drawn.
  // tile: width and height, pixels. tileBegin, tileEnd: the tiles drawn, in row-major
  // order from the bottom left (the viewer's sliced refinement draws a few each frame).
  void drawSample(const Scene& scene, const CameraBasis& cam, int w, int h, int sampleIndex,
                  glm::ivec2 tile, const std::function<void()>& afterTile,
                  const AdaptiveSampler* adaptive = nullptr, int tileBegin = 0,
                  int tileEnd = std::numeric_limits<int>::max(), const PixelGrid& grid = {},
                  int firstRow = 0) {
    FrameUniforms u =
        makeFrameUniforms(scene, cam, terrain->heightfield, terrain->frame, w * grid.stride,
                          h * grid.stride, scene.render.firstSample + sampleIndex, grid);
    glNamedBufferSubData(frameUbo.get(), 0, sizeof u, &u);
    if (!scene.objects.empty()) {
      const ObjectUniforms objs = makeObjectUniforms(scene, cam);
      glNamedBufferSubData(objectUbo.get(), 0, sizeof objs, &objs);
    }
    if (!scene.lights.empty()) {
      const LightUniforms lights = makeLightUniforms(scene, cam);
      glNamedBufferSubData(lightUbo.get(), 0, sizeof lights, &lights);
    }
    // Only the pass's first sample writes the per-pixel record (see beginPass): the pixel's
    // centre, unless render.first_sample moved the range off sample 0.
    glBlendColor(0.0f, 0.0f, 0.0f, sampleIndex == 0 ? 1.0f : 0.0f);
    const int tilesX = (w + tile.x - 1) / tile.x, tilesY = (h - firstRow + tile.y - 1) / tile.y;
    for (int ty = 0; ty < tilesY; ++ty)
      for (int tx = 0; tx < tilesX; ++tx) {
        const int index = ty * tilesX + tx;
        if (index < tileBegin || index >= tileEnd) continue;
        const int x0 = tx * tile.x, y0 = firstRow + ty * tile.y;
        if (adaptive && !adaptive->anyActiveIn(x0, y0, x0 + tile.x, y0 + tile.y)) {
          if (afterTile) afterTile();
          continue;
        }
        glScissor(x0, y0, std::min(tile.x, w - x0), std::min(tile.y, h - y0));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        if (afterTile) afterTile();
      }
  }

  // llvmpipe compiles a program's machine code at its first draw in each state, which
  // takes about 0.5 s here for the default scene's program: a one-pixel draw moves that
  // out of the frames that are timed or seen. Every sample draws in the same state (the
  // record is kept by the blend constant, beginPass), so one draw compiles for all.
  void warmUpDraws(const Scene& scene, const CameraBasis& cam) {
    drawSample(scene, cam, 1, 1, 0, {1, 1}, {});
    glFinish();
  }

  void endPass() {
    glDisable(GL_SCISSOR_TEST);
    for (GLuint target = 0; target < GLuint(kTargetCount); ++target) glDisablei(GL_BLEND, target);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  // The radiance and the record always; the AOV targets and the edge signal only where
  // the program writes them (HAS_AOV, HAS_ADAPTIVE). Returns the count of draw buffers.
  int setDrawBuffers(FeatureMask programMask) {
    const bool aovs = (programMask & kFeatureAov) != 0,
               edges = (programMask & kFeatureAdaptive) != 0;
    const GLenum bufs[kTargetCount] = {
        GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GLenum(aovs ? GL_COLOR_ATTACHMENT2 : GL_NONE),
        GLenum(aovs ? GL_COLOR_ATTACHMENT3 : GL_NONE), GL_COLOR_ATTACHMENT4};
    const int count = edges ? 5 : aovs ? 4 : 2;
    glNamedFramebufferDrawBuffers(fbo.get(), count, bufs);
    return count;
  }

  void ensureTargets(int w, int h) {
    if (w == targetW && h == targetH) return;
    const bool spareFits = w == spareW && h == spareH;
    // The spare keeps the larger of the two sets: the still image's, while the moving
    // frames' size follows the frame rate.
    const bool keepCurrent = spareFits || double(targetW) * targetH >= double(spareW) * spareH;
    for (int i = 0; i < kTargetCount; ++i) {
      if (keepCurrent) std::swap(targets[i], spareTargets[i]);
      if (!spareFits) {
        targets[i] = gl::Texture::create(GL_TEXTURE_2D);
        // The edge signal is judged at display precision (and its ids are small
        // integers): half floats, half the memory of the others.
        glTextureStorage2D(targets[i].get(), 1, i == kTargetEdgeSignal ? GL_RGBA16F : GL_RGBA32F, w,
                           h);
      }
      glNamedFramebufferTexture(fbo.get(), GLenum(GL_COLOR_ATTACHMENT0 + i), targets[i].get(), 0);
    }
    if (keepCurrent) {
      std::swap(spareW, targetW);
      std::swap(spareH, targetH);
    }
    setDrawBuffers(0);
    if (glCheckNamedFramebufferStatus(fbo.get(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw InternalError("render target framebuffer is incomplete");
    targetW = w;
    targetH = h;
  }

  // Reads attachment back into a channels-wide image, flipping GL's bottom-up rows.
  // RGBA floats in GL's row order (row 0 at the bottom).
  std::vector<float> readTargetRaw(int attachment, int w, int h) {
    std::vector<float> rgba(size_t(w) * h * 4);
    glNamedFramebufferReadBuffer(fbo.get(), GLenum(GL_COLOR_ATTACHMENT0 + attachment));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    return rgba;
  }

  Image readTarget(int attachment, int w, int h, int channels) {
    const std::vector<float> rgba = readTargetRaw(attachment, w, h);
    Image img = makeImage(w, h, channels);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < channels; ++c)
          img.pixels[(size_t(y) * w + x) * channels + c] =
              rgba[(size_t(h - 1 - y) * w + x) * 4 + c];
    return img;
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
  m.finishPendingUploads();  // the last map's, before its textures go
  m.uploadMs = 0.0;
  m.heights = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint heights = m.heights.get();
  // R32F: llvmpipe filters 8-bit unorm in 8-bit fixed point, and the march needs the
  // exact sample values the CPU reference uses.
  glTextureStorage2D(heights, 1, GL_R32F, hf.width, hf.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(heights, 0, 0, 0, hf.width, hf.height, GL_RED, GL_FLOAT, hf.values.data());
  // Gathered, never filtered by the hardware: the bilinear is done by hand in float.
  glTextureParameteri(heights, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(heights, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(heights, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(heights, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  m.cones = coneTexture(t.cones);
  m.relaxedCones = coneTexture(t.relaxedCones);

  // The max-mip pyramid: one mip level per pyramid level, fetched exactly.
  m.maxMip = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint maxMip = m.maxMip.get();
  if (t.maxMip) {
    const auto& levels = t.maxMip->levels;
    glTextureStorage2D(maxMip, GLsizei(levels.size()), GL_R32F, levels[0].width, levels[0].height);
    for (size_t l = 0; l < levels.size(); ++l)
      glTextureSubImage2D(maxMip, GLint(l), 0, 0, levels[l].width, levels[l].height, GL_RED,
                          GL_FLOAT, levels[l].values.data());
  } else {
    glTextureStorage2D(maxMip, 1, GL_R32F, 1, 1);
    const float above = 3e38f;  // never skip: every ray descends (unused without the method)
    glTextureSubImage2D(maxMip, 0, 0, 0, 1, 1, GL_RED, GL_FLOAT, &above);
  }
  glTextureParameteri(maxMip, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
  glTextureParameteri(maxMip, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  // Material textures: sRGB, full mip chain, trilinear, anisotropic up to
  // render.anisotropy. On llvmpipe any anisotropy above 1 costs about 25x in texturing
  // (a 480x270 frame: 0.44 s trilinear, 9.4-11 s at 2x-16x), so 1 is the default there.
  GLfloat maxAniso = 1.0f;
  glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &maxAniso);
  const float anisotropy = std::min(maxAniso, float(t.anisotropy));
  for (int i = 0; i < 3; ++i)
    m.materials[i] = srgbMipmapped(t.materials[size_t(i)], GL_REPEAT, anisotropy);
  // The colour map is draped once over the map: clamped, not repeated.
  m.colourMap = srgbMipmapped(t.colourMap, GL_CLAMP_TO_EDGE, anisotropy);

  // The shading slopes (terrain/heightfield.h sampleSlopes) and the material masks
  // (terrain/masks.h), read by the pixel's footprint: computed (the masks baked, 0.3 s
  // for 1025^2 here, unless cached) on a worker thread while this one compiles. The
  // worker has its own copy of the map, whatever becomes of the asset.
  m.slopes = perSampleTexture(hf.width, hf.height, 2);
  m.masks = perSampleTexture(hf.width, hf.height, 3);
  auto map = std::make_shared<const Heightfield>(hf);
  const TerrainFrame frame = t.frame;
  m.pendingLevels.push_back({m.slopes.get(), std::async(std::launch::async, [map, frame] {
                               return perSampleLevels(map->width, map->height,
                                                      sampleSlopes(*map, frame));
                             })});
  m.pendingLevels.push_back({m.masks.get(), std::async(std::launch::async, [map, frame] {
                               return perSampleLevels(map->width, map->height,
                                                      loadOrBakeTerrainMasks(*map, frame).values);
                             })});
  m.terrain = &t;
  m.sunShadow = gl::Texture();  // another map: baked again on first use
  m.scatterTable = gl::Texture();
  m.scatterBlocks = gl::Texture();
  glFinish();
  m.uploadMs += msSince(t0);
}

void Renderer::Impl::prefilter(const SkyAsset& sky) {
  auto t0 = Clock::now();
  const int size = std::min(kSpecularSize, sky.cube.size);
  specularLevels = terra::specularLevels(size);
  skySpecular = gl::Texture::create(GL_TEXTURE_CUBE_MAP);
  const GLuint spec = skySpecular.get();
  glTextureStorage2D(spec, specularLevels, GL_RGBA16F, size, size);
  glTextureParameteri(spec, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(spec, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  clampToEdge(spec);

  const std::string cachePath = specularCachePath(sky.hash, size);
  std::vector<uint16_t> data(specularChainHalfs(size, specularLevels));
  if (readSpecularCache(cachePath, data)) {
    size_t off = 0;
    for (int l = 0; l < specularLevels; ++l) {
      const int s = size >> l;
      glTextureSubImage3D(spec, l, 0, 0, 0, s, s, 6, GL_RGBA, GL_HALF_FLOAT, data.data() + off);
      off += size_t(s) * s * 6 * 4;
    }
    prefilterFromCache = true;
    prefilterMs = msSince(t0);
    return;
  }
  GLuint prog = programs.get("render/fullscreen.vert", "sky/prefilter.frag");
  glUseProgram(prog);
  glBindVertexArray(vao.get());
  glBindTextureUnit(ids::kUnitPrefilterInput, skyCube.get());
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, prefilterFbo.get());
  glProgramUniform1f(prog, 2, float(skyCubeSize));
  for (int l = 0; l < specularLevels; ++l) {
    const int s = size >> l;
    const float roughness = specularLevels > 1 ? float(l) / float(specularLevels - 1) : 0.0f;
    glViewport(0, 0, s, s);
    glProgramUniform1f(prog, 1, roughness);
    glProgramUniform1i(prog, 3, l == 0 ? 1 : kPrefilterSamples);
    glProgramUniform1f(prog, 4, float(s));
    for (int face = 0; face < 6; ++face) {
      glNamedFramebufferTextureLayer(prefilterFbo.get(), GL_COLOR_ATTACHMENT0, spec, l, face);
      glNamedFramebufferDrawBuffer(prefilterFbo.get(), GL_COLOR_ATTACHMENT0);
      glProgramUniform1i(prog, 0, face);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glFinish();
  prefilterFromCache = false;
  prefilterMs = msSince(t0);
  size_t off = 0;
  for (int l = 0; l < specularLevels; ++l) {
    const int s = size >> l;
    const size_t n = size_t(s) * s * 6 * 4;
    glGetTextureImage(spec, l, GL_RGBA, GL_HALF_FLOAT, GLsizei(n * 2), data.data() + off);
    off += n;
  }
  writeSpecularCache(cachePath, data);
}

void Renderer::setSky(const SkyAsset& sky, const Scene& scene) {
  Impl& m = *impl_;
  TM_CHECK(sky.cube.size > 0);
  // A small sky (the procedural one's faces are 128 pixels unless the scene asks more) is
  // magnified on screen: a 128-pixel face's texel spans 0.7 degrees, seven pixels of a
  // 960x540 view. Bilinear magnification alone draws every sharp edge in it, a cloud's,
  // as a staircase of texels; twice the texels a side from its cubic B-spline make the
  // edges smooth curves, at a fetch a pixel as before (about 45 ms a render for
  // 128-pixel faces, smoothing and upload).
  Cubemap smoothed;
  if (sky.cube.size <= kSmoothedSkyMaxFace) smoothed = upsampleCubemapSmooth(sky.cube, 2);
  const Cubemap& uploaded = smoothed.size > 0 ? smoothed : sky.cube;
  const int size = uploaded.size;
  GLint maxCube = 0;
  glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &maxCube);
  if (size > maxCube)
    throw InputError(sky.source, "sky faces of " + std::to_string(size) +
                                     " pixels exceed the GL limit of " + std::to_string(maxCube));
  m.skyCube = gl::Texture::create(GL_TEXTURE_CUBE_MAP);
  m.skyCubeSize = size;
  const GLuint cube = m.skyCube.get();
  glTextureStorage2D(cube, mipLevelCount(size), GL_RGBA16F, size, size);
  // Each face's chain alone, as GL's own generation for a cube (alpha is 1: RGB uploads).
  for (int face = 0; face < 6; ++face) {
    const Image& f = uploaded.faces[size_t(face)];
    TM_CHECK(f.width == size && f.height == size && f.channels == 3);
    uploadWithMips(cube, f.pixels.data(), size, size, 3, face);
  }
  glTextureParameteri(cube, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(cube, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  clampToEdge(cube);
  // Anisotropic where the driver does it right. Not on llvmpipe (Mesa 22.3): its
  // anisotropic filter takes the implicit derivatives even under textureLod, and across
  // a cube edge they jump from one face's coordinates to another's, which draws a dotted
  // line along every edge. A sky seen from inside is never at a grazing angle, so
  // trilinear loses little there.
  if (m.context.renderer().find("llvmpipe") == std::string::npos) {
    GLfloat maxAniso = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &maxAniso);
    glTextureParameterf(cube, GL_TEXTURE_MAX_ANISOTROPY, std::min(maxAniso, 16.0f));
  }
  m.prefilter(sky);
  SkyUniforms u{};
  const auto sh = shShaderCoefficients(sky.sh);
  for (int i = 0; i < 9; ++i) u.sh[i] = sh[size_t(i)];
  u.params =
      glm::vec4(float(scene.sky.intensity), sky.drawSunDisc ? float(sky.sunDiscVisibility) : 0.0f,
                float(m.specularLevels), 0.0f);
  const double a = glm::radians(scene.sky.rotationDeg);
  u.rotation = glm::vec4(float(std::cos(a)), float(std::sin(a)), 0.0f, 0.0f);
  glNamedBufferSubData(m.skyUbo.get(), 0, sizeof u, &u);
  m.haveSky = true;
}

// A scene built by hand (tests) rather than prepared (render/prepare_scene.h) may still
// say auto; it is resolved on the terrain the renderer holds, in a copy only then.
static const Scene& methodResolved(const Scene& scene, const TerrainAsset* terrain,
                                   std::optional<Scene>& storage) {
  if (scene.render.method != MarchMethod::Auto) return scene;
  TM_CHECK_MSG(terrain != nullptr, "setTerrain before render");
  storage = scene;
  storage->render.method = resolveMarchMethod(MarchMethod::Auto, *terrain);
  return *storage;
}

void Renderer::renderSample(const Scene& scene, int width, int height, int sampleIndex) {
  const int whole = std::max(width, height);
  renderSampleTiles(scene, width, height, sampleIndex, 0, 1, whole, whole);
}

void Renderer::warmUp(const Scene& authored, int width, int height) {
  Impl& m = *impl_;
  std::optional<Scene> storage;
  const Scene& scene = methodResolved(authored, m.terrain, storage);
  m.beginPass(m.interactiveProgram(scene), scene, width, height, true, true);
  m.warmUpDraws(scene, makeCamera(scene.camera));
  m.endPass();
}

int Renderer::tileCount(int width, int height, int tileWidth, int tileHeight) {
  return ((width + tileWidth - 1) / tileWidth) * ((height + tileHeight - 1) / tileHeight);
}

void Renderer::renderSampleTiles(const Scene& authored, int width, int height, int sampleIndex,
                                 int tileBegin, int tileEnd, int tileWidth, int tileHeight) {
  Impl& m = *impl_;
  std::optional<Scene> storage;
  const Scene& scene = methodResolved(authored, m.terrain, storage);
  TM_CHECK(tileWidth > 0 && tileHeight > 0 && tileBegin >= 0 && tileBegin < tileEnd);
  m.beginPass(m.interactiveProgram(scene), scene, width, height,
              sampleIndex == 0 && tileBegin == 0);
  m.drawSample(scene, makeCamera(scene.camera), width, height, sampleIndex, {tileWidth, tileHeight},
               {}, nullptr, tileBegin, tileEnd);
  m.endPass();
}

void Renderer::renderInterleaved(const Scene& authored, int width, int height, int block,
                                 glm::ivec2 offset, int bandRows, int bandBegin, int bandEnd,
                                 bool clear) {
  Impl& m = *impl_;
  TM_CHECK(block >= 1 && width % block == 0 && height % block == 0 && offset.x >= 0 &&
           offset.x < block && offset.y >= 0 && offset.y < block);
  TM_CHECK(bandRows > 0 && bandBegin >= 0 && bandBegin < bandEnd);
  std::optional<Scene> storage;
  const Scene& scene = methodResolved(authored, m.terrain, storage);
  const int w = width / block, h = height / block;
  const int rowBegin = int(std::min<long long>(h, 1LL * bandBegin * bandRows));
  const int rowEnd = int(std::min<long long>(h, 1LL * bandEnd * bandRows));
  TM_CHECK(rowBegin < rowEnd);
  m.beginPass(m.interactiveProgram(scene), scene, w, h, clear);
  // The bands in one draw (one scissor): llvmpipe bins a draw's pixels in 64x64 tiles, and
  // a draw a band would bin the tiles that straddle two bands twice.
  m.drawSample(scene, makeCamera(scene.camera), w, h, 0, {w, rowEnd - rowBegin}, {}, nullptr, 0, 1,
               PixelGrid{block, offset}, rowBegin);
  m.endPass();
}

unsigned Renderer::radianceTexture() const {
  return impl_->targets[0].get();
}

unsigned Renderer::auxTexture() const {
  return impl_->targets[1].get();
}

double Renderer::lastCompileMs() const {
  return impl_->lastCompileMs;
}

double Renderer::skyPrefilterMs() const {
  return impl_->prefilterMs;
}
bool Renderer::skyPrefilterFromCache() const {
  return impl_->prefilterFromCache;
}

RenderOutput Renderer::render(const Scene& authored,
                              const std::function<void(int, int)>& progress) {
  Impl& m = *impl_;
  TM_CHECK_MSG(m.terrain != nullptr, "setTerrain before render");
  std::optional<Scene> storage;
  const Scene& scene = methodResolved(authored, m.terrain, storage);
  TM_CHECK_MSG(m.haveSky, "setSky before render");
  const int W = scene.render.width, H = scene.render.height, spp = scene.render.spp;
  const FeatureMask mask = featuresFor(scene);
  TM_CHECK_MSG(!(mask & kFeatureMaterialTextures) || m.materials[0],
               "the scene uses material textures that the terrain asset did not load");
  TM_CHECK_MSG(!(mask & kFeatureColourMap) || m.colourMap,
               "the scene drapes a colour map that the terrain asset did not load");
  TM_CHECK_MSG(!(mask & (kMethodMaxMip | kMethodCone)) || m.terrain->maxMip,
               "the cone and maxmip methods need the terrain asset's max-mip pyramid");
  const TerrainProgram& prog = m.terrainProgram(programFeatures(scene));

  RenderOutput out;
  RenderStats& st = out.stats;
  st.width = W;
  st.height = H;
  st.spp = spp;
  st.backend = backendName(m.context.backend());
  st.glRenderer = m.context.renderer();
  st.glPlatform = m.context.platform();
  st.method = enumName(scene.render.method);
  st.steps = marchBudget(scene, m.terrain->heightfield);
  st.compileMs = m.lastCompileMs;
  st.uploadMs = m.uploadMs;
  st.skyPrefilterMs = m.prefilterMs;
  st.skyPrefilterFromCache = m.prefilterFromCache;
  st.defines = prog.defines;

  // Adaptive sampling (render/adaptive.h): from the minimum on, each pass first asks which
  // pixels go on, and the depth test stops the rest before they are shaded (depth 1 lets
  // the full-screen triangle's 0.5 through, 0 does not). A test, not a discard: llvmpipe
  // skips a block whose every pixel fails it, where a discarded pixel would still run as
  // a helper for its quad's derivatives. Set up before the warm-up, whose draws then JIT
  // the depth-tested variant too.
  std::optional<AdaptiveSampler> sampler;
  gl::Texture stopped;
  std::vector<float> depths;
  if (mask & kFeatureAdaptive) {
    sampler.emplace(W, H, scene.render.noiseThreshold, std::exp2(scene.render.exposure));
    stopped = gl::Texture::create(GL_TEXTURE_2D);
    glTextureStorage2D(stopped.get(), 1, GL_DEPTH_COMPONENT32F, W, H);
    depths.assign(size_t(W) * H, 1.0f);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(stopped.get(), 0, 0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depths.data());
    glNamedFramebufferTexture(m.fbo.get(), GL_DEPTH_ATTACHMENT, stopped.get(), 0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_FALSE);
  }
  m.sunShadowMs = 0.0;
  m.cloudShadowMs = 0.0;
  m.scatterTableMs = 0.0;
  m.beginPass(prog, scene, W, H, true, true);  // bakes the shadow maps if it must
  st.sunShadowMs = m.sunShadowMs;
  st.cloudShadowMs = m.cloudShadowMs;
  st.scatterTableMs = m.scatterTableMs;
  const CameraBasis cam = makeCamera(scene.camera);
  {
    auto tw = Clock::now();
    m.warmUpDraws(scene, cam);  // out of frameMs
    st.warmupMs = msSince(tw);
    m.beginPass(prog, scene, W, H, true);
    st.uploadMs = m.uploadMs;  // now with the levels that waited for the warm-up
  }
  const int tile = scene.render.tileSize;
  const int totalDraws = tileCount(W, H, tile, tile) * spp;
  int draws = 0;

  // The noise's verdicts from the minimum on; the edges' once, after the first sample.
  const bool byNoise = sampler && scene.render.noiseThreshold > 0.0;
  const int minSamples = byNoise ? AdaptiveSampler::minimumSamples(spp) : spp;
  const bool byEdges = sampler && scene.render.aaContrast > 0.0;

  gl::Query query = gl::Query::create(GL_TIME_ELAPSED);
  glFinish();
  auto t0 = Clock::now();
  glBeginQuery(GL_TIME_ELAPSED, query.get());
  for (int s = 0; s < spp; ++s) {
    const bool judgeEdges = byEdges && s == 1, judgeNoise = byNoise && s >= minSamples;
    if (judgeEdges || judgeNoise) {
      if (judgeEdges) {
        // The first sample as it will be seen, less the detail filtered by footprint (the
        // edge signal, terrain.frag), with the exposure that auto_exposure would add
        // judged on it alone; toDisplay passes its alpha, the first surface's id, through.
        const Image first{W, H, 4, m.readTargetRaw(Impl::kTargetEdgeSignal, W, H)};
        const double stops =
            scene.render.exposure + (scene.render.autoExposure ? autoExposureStops(first) : 0.0);
        const Image shown = toDisplay(first, float(stops), scene.render.toneMap);
        sampler->stopSmooth(shown.pixels, 4, scene.render.aaContrast);
      }
      if ((judgeNoise ? sampler->update(m.readTargetRaw(0, W, H)) : sampler->activeCount()) == 0)
        break;
      for (size_t p = 0; p < depths.size(); ++p) depths[p] = sampler->active()[p] ? 1.0f : 0.0f;
      glTextureSubImage2D(stopped.get(), 0, 0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT,
                          depths.data());
    }
    m.drawSample(
        scene, cam, W, H, s, glm::ivec2(tile),
        [&] {
          // Finishing each tile keeps the progress bar honest and bounds the work queued.
          glFinish();
          ++draws;
          if (progress) progress(draws, totalDraws);
        },
        sampler ? &*sampler : nullptr);
    if (sampler) sampler->countPass();
  }
  if (progress && draws < totalDraws) progress(totalDraws, totalDraws);
  glEndQuery(GL_TIME_ELAPSED);
  glFinish();
  st.frameMs = msSince(t0);
  GLuint64 ns = 0;
  glGetQueryObjectui64v(query.get(), GL_QUERY_RESULT, &ns);
  st.gpuQueryMs = double(ns) * 1e-6;

  out.radiance = m.readTarget(0, W, H, 3);
  out.aux = m.readTarget(1, W, H, 4);
  if (featuresFor(scene) & kFeatureAov) {
    out.aovNormal = m.readTarget(2, W, H, 4);
    out.aovAlbedo = m.readTarget(3, W, H, 4);
  }
  m.endPass();
  if (sampler) {
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glNamedFramebufferTexture(m.fbo.get(), GL_DEPTH_ATTACHMENT, 0, 0);
    // The per-pixel counts, flipped to the images' row order (row 0 at the top).
    std::vector<float> samples(size_t(W) * H);
    for (int y = 0; y < H; ++y)
      std::copy_n(sampler->samples().begin() + std::ptrdiff_t(size_t(H - 1 - y) * W), W,
                  samples.begin() + std::ptrdiff_t(size_t(y) * W));
    finishRenderOutput(out, spp, &samples);
  } else {
    finishRenderOutput(out, spp);
  }
  return out;
}

}  // namespace terra
