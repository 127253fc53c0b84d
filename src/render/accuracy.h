// Per-pixel accuracy of a GPU terrain march against the exact CPU reference
// (terrain/reference.h), for the primary rays of a scene's camera.
//
// Classification allows for float, whose rounding of camera-relative positions grows
// with distance: eps(t) = 1e-4 m + 1e-5 * t. Each pixel's ray is traced again shifted
// by eps four ways across itself (its "neighbourhood": it contains a shift of eps along
// any surface normal's part across the ray, so a sheer wall's edge or a needle's tip,
// where a vertical margin is worth nothing, gets the same margin as flat ground). A pixel
// is a hole when the reference hits with every shifted ray but the GPU missed, and a
// false hit when every shifted ray misses but the GPU hit; a disagreement within the
// neighbourhood is ambiguous and counted apart. Depth error is the distance from the
// GPU's t to the span of the neighbourhood's hit distances, so grazing a tip by a
// millimetre and hitting the ground behind it is no error, while a wrong depth still is.
#pragma once

#include <string>

#include "core/image_io.h"
#include "render/camera.h"
#include "scene/scene.h"
#include "terrain/heightfield.h"

namespace terra {

// The pixel counts both comparisons share.
struct HitCounts {
  long pixels = 0;
  long referenceHits = 0;
  long gpuHits = 0;
  long holes = 0;
  long falseHits = 0;
  long grazing = 0;  // ambiguous within the tolerance (JSON: grazing_ambiguous)
  HitCounts& operator+=(const HitCounts& o) {
    pixels += o.pixels, referenceHits += o.referenceHits, gpuHits += o.gpuHits;
    holes += o.holes, falseHits += o.falseHits, grazing += o.grazing;
    return *this;
  }
};

struct AccuracyReport : HitCounts {
  double depthErrorMaxMetres = 0.0;
  double depthErrorMeanMetres = 0.0;
  double depthErrorMaxTexels = 0.0;  // metres / smaller cell side
  double depthErrorMeanTexels = 0.0;
  double depthErrorMaxRelative = 0.0;  // |t_gpu - t_ref| / t_ref
  double depthErrorMeanRelative = 0.0;
};

// The unit direction of pixel (x, y) (row 0 at the top) through its centre, computed in
// float exactly as shaders/render/terrain.frag does, then widened to double.
glm::dvec3 primaryRayDirection(const CameraBasis& cam, int x, int y, int width, int height);

// aux is the renderer's per-pixel record (channel 0: hit t or -1). If errorImage is not
// null it receives an RGB visualisation: holes red, false hits magenta, depth error
// as a grey ramp (white = 0.05 texel or more), misses black.
AccuracyReport measureAccuracy(const Scene& scene, const Heightfield& hf, const TerrainFrame& frame,
                               const Image& aux, Image* errorImage = nullptr);

// The SDF objects' primary hits against a CPU reference in double: inside each group's
// bounding sphere, up to the exact terrain hit, a march in fixed steps of an eighth of
// the pixel footprint (never trusting the distance bound, so an overstepping estimate
// shows), with the first sign change refined by bisection. The tolerance is the
// shader's, a fifth of the pixel footprint: a hole is a reference hit that dips deeper
// than it and that the GPU missed; a false hit is a GPU hit on a ray whose reference
// clearance stays above twice it. Rays between, and reference hits within twice it of
// the terrain behind (where an object meets the ground), are ambiguous (grazing).
struct ObjectAccuracyReport : HitCounts {
  double depthErrorMaxMetres = 0.0;
  double depthErrorMeanMetres = 0.0;
  double depthErrorMaxPixels = 0.0;  // metres / the pixel footprint at that distance
  double depthErrorMeanPixels = 0.0;
  double referenceMs = 0.0;
};

// aux channel 3 is the GPU's object hit t or -1. errorImage as for measureAccuracy: holes
// red, false hits magenta, depth error grey (white = 0.1 pixel or more).
ObjectAccuracyReport measureObjectAccuracy(const Scene& scene, const Heightfield& hf,
                                           const TerrainFrame& frame, const Image& aux,
                                           Image* errorImage = nullptr);

}  // namespace terra
