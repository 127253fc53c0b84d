#include "render/render_stats.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace terra {

void finishRenderOutput(RenderOutput& out, int spp, const std::vector<float>* samplesPerPixel) {
  RenderStats& st = out.stats;
  const size_t pixels = size_t(out.radiance.width) * out.radiance.height;
  TM_CHECK(!samplesPerPixel || samplesPerPixel->size() == pixels);
  double stepSum = 0.0, stepSumBox = 0.0;
  long inBox = 0;
  st.samplesTaken = 0;
  st.samplesPerPixelMin = spp;
  st.samplesPerPixelMax = 0;
  out.samples = makeImage(out.radiance.width, out.radiance.height, 1);
  for (size_t p = 0; p < pixels; ++p) {
    const int n = samplesPerPixel ? int((*samplesPerPixel)[p]) : spp;
    TM_CHECK(n >= 1);
    out.samples.pixels[p] = float(n);
    st.samplesTaken += n;
    st.samplesPerPixelMin = std::min(st.samplesPerPixelMin, n);
    st.samplesPerPixelMax = std::max(st.samplesPerPixelMax, n);
    const float inv = 1.0f / float(n);
    bool bad = false;
    for (int c = 0; c < 3; ++c) {
      float& v = out.radiance.pixels[p * 3 + c];
      v *= inv;
      if (!std::isfinite(v)) bad = true;
    }
    if (bad) ++st.nanPixels;
    const float* aux = &out.aux.pixels[p * 4];
    const float steps = aux[kAuxSteps];
    stepSum += steps;
    if (steps > 0.0f) {
      stepSumBox += steps;
      ++inBox;
    }
    st.stepsMax = std::max(st.stepsMax, int(steps));
    if (aux[kAuxExhausted] > 0.5f) ++st.budgetExhausted;
    if (aux[kAuxTerrainT] >= 0.0f) ++st.terrainPixels;
  }
  st.samplesPerPixelMean = double(st.samplesTaken) / double(pixels);
  st.stepsMean = stepSum / double(pixels);
  st.stepsMeanInBox = inBox ? stepSumBox / double(inBox) : 0.0;
}

}  // namespace terra
