// What one render returns beside its pixels, and the CPU pass that derives it from the
// read-back targets (no GL here, so it is unit-tested on made-up images).
#pragma once

#include <string>
#include <vector>

#include "core/image_io.h"

namespace terra {

struct RenderStats {
  int width = 0, height = 0, spp = 0;
  std::string backend, glRenderer, glPlatform, method;
  int steps = 0;
  double frameMs = 0.0;     // all passes, bracketed by glFinish, steady clock
  double gpuQueryMs = 0.0;  // GL_TIME_ELAPSED over the same passes (unreliable on llvmpipe)
  double compileMs = 0.0;   // 0 when the program came from the cache
  double warmupMs = 0.0;    // the driver's first draws of the program (its JIT), before frameMs
  // The terrain's textures: their upload, and the wait for the slopes and masks computed
  // beside the warm-up.
  double uploadMs = 0.0;
  // The clouds' and the sun's shadow maps and the trees' table, baked and uploaded (0 when
  // reused or unused).
  double cloudShadowMs = 0.0;
  double sunShadowMs = 0.0;
  double scatterTableMs = 0.0;
  double skyPrefilterMs = 0.0;
  bool skyPrefilterFromCache = false;
  double stepsMean = 0.0;       // march iterations per primary ray, all pixels
  double stepsMeanInBox = 0.0;  // the same over rays that enter the terrain's box
  int stepsMax = 0;
  long nanPixels = 0;
  long budgetExhausted = 0;  // primary rays that ran out of steps
  long terrainPixels = 0;
  // Samples actually taken (render.noise_threshold and render.aa_contrast stop pixels
  // early; else spp each).
  long samplesTaken = 0;
  double samplesPerPixelMean = 0.0;
  int samplesPerPixelMin = 0, samplesPerPixelMax = 0;
  std::vector<std::string> defines;
};

// The aux target's channels, per pixel, for the centre ray of sample 0.
inline constexpr int kAuxTerrainT = 0;   // terrain hit distance, metres, or -1
inline constexpr int kAuxSteps = 1;      // terrain march iterations
inline constexpr int kAuxExhausted = 2;  // 1 when the march ran out of budget
inline constexpr int kAuxObjectT = 3;    // SDF object hit distance, metres, or -1

struct RenderOutput {
  Image radiance;  // RGB linear, mean over samples, row 0 at the top
  Image aux;       // four channels, kAux*
  // With kFeatureAov, the centre ray's first surface: xyz = world normal, w = object
  // group or -1 (terrain), -2 (sky); and rgb = albedo, w = material or -1. Else empty.
  Image aovNormal, aovAlbedo;
  // The samples each pixel took (one channel; render.noise_threshold and
  // render.aa_contrast stop pixels early), row 0 at the top.
  Image samples;
  RenderStats stats;
};

// Divides the summed radiance by each pixel's sample count (spp, or samplesPerPixel in the
// images' row order when adaptive sampling stopped pixels early), keeps the counts in
// out.samples, and fills the pixel statistics (NaN pixels, steps, exhausted budgets,
// terrain pixels, samples taken) of stats from the radiance and aux images.
void finishRenderOutput(RenderOutput& out, int spp,
                        const std::vector<float>* samplesPerPixel = nullptr);

}  // namespace terra
