// terramarch-bench --profile: where a scene's frame time goes, feature by feature.
#pragma once

#include <string>
#include <vector>

#include "gl/context.h"

namespace terra {

// Renders each scene (1 spp, width x height) with everything it uses, then with each of
// its features compiled out in turn (RenderDesc::disabledFeatures), and with the bounces
// cut to 0; the variants alternate within each of reps rounds, after one warm-up render
// each (compile and JIT). Prints a markdown table per scene: each feature's cost in ms
// (the full frame's median less the median without it) and as a share of the frame.
// Scenes whose heightmap is missing are reported skipped.
// With uber, instead: the specialized program against the uber one (every feature
// compiled in and switched by uniform, render/features.h kDebugUberShader), alternated
// the same way: each one's median, their ratio, and the largest difference between their
// displayed images in 1/255.
void runProfile(GLContext& context, const std::vector<std::string>& scenePaths, int width,
                int height, int reps, bool uber = false);

}  // namespace terra
