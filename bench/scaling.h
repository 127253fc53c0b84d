// terramarch-bench --scaling: how the frame time grows with the work, on the default scene
// (and the hero for the bounces), one variable at a time.
#pragma once

#include <string>

#include "gl/context.h"

namespace terra {

// Prints markdown tables of the median frame time (1 spp, after a warm-up render each)
// over reps rounds against: the resolution (320x180 ... 1920x1080); the heightmap's size
// (the default map resampled over the same extent to 257^2 ... 8193^2, for cone and
// maxmip, with each one's preparation time and the process's resident memory; the cone
// map is baked up to 4097^2 only, a larger bake taking minutes); the number of SDF
// objects (1 ... 32 spheres on the ground in view) and of point lights (0 ... 8); and the
// hero's bounce depth (0 ... 4). Writes the rows to csvPath too when given.
// workDir: where the resampled heightmaps are written (they are large).
void runScaling(GLContext& context, const std::string& sourceDir, const std::string& workDir,
                int reps, const std::string& csvPath);

}  // namespace terra
