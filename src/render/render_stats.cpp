#include "render/render_stats.h"

#include <algorithm>
#include <cmath>

namespace terra {

void finishRenderOutput(RenderOutput& out, int spp) {
  RenderStats& st = out.stats;
  const size_t pixels = size_t(out.radiance.width) * out.radiance.height;
  const float inv = 1.0f / float(spp);
  double stepSum = 0.0, stepSumBox = 0.0;
  long inBox = 0;
  for (size_t p = 0; p < pixels; ++p) {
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
  st.stepsMean = stepSum / double(pixels);
  st.stepsMeanInBox = inBox ? stepSumBox / double(inBox) : 0.0;
}

}  // namespace terra
