// The shader feature set. A scene's features become "#define HAS_FOG 1"-style lines
// at the top of the fragment shader, and the program cache is keyed by this mask, so
// a scene compiles only what it uses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace terra {

using FeatureMask = uint64_t;

enum Feature : FeatureMask {
  kFeatureShadows = 1u << 0,    // sun shadow rays through the terrain intersector
  kFeatureFog = 1u << 1,        // analytic height-exponential fog
  kFeatureColourMap = 1u << 2,  // an image draped over the terrain (terrain.colour_map)
  // Biplanar rock/grass/snow textures: the terrain palette (off with terrain.albedo) or a
  // textured material.
  kFeatureMaterialTextures = 1u << 3,
  kFeatureSdf = 1u << 4,     // SDF objects: sphere tracing, object shading, their soft shadows
  kFeatureAo = 1u << 5,      // ambient occlusion: terrain horizon-based, objects by SDF samples
  kFeatureLights = 1u << 6,  // point and spot lights, with their shadows
  kFeatureAov = 1u << 7,     // the centre ray's normal, ids and albedo (render.aovs n, id, albedo)
  kMethodCone = 1u << 8,
  kMethodPom = 1u << 9,
  kMethodLinear = 1u << 10,
  kMethodMaxMip = 1u << 11,
  kMethodRelaxed = 1u << 12,
  kMethodRelaxedBinary = 1u << 13,
  kFeatureWater = 1u << 14,  // a water plane (terrain.water_level)
  kFeatureSkirt = 1u << 15,  // flat ground beyond the map (terrain.edge = skirt)
  // Checks (render.object_bounds = false, render.debug_nan).
  kDebugNoObjectBounds = 1u << 16,
  kDebugNan = 1u << 17,
  kFeatureAerialPerspective = 1u << 18,  // the atmosphere between the eye and surfaces
  // Adaptive sampling (render.noise_threshold, render.aa_contrast): squared luminance
  // summed; stopped pixels fail an early depth test.
  kFeatureAdaptive = 1u << 19,
  kFeatureDetail = 1u << 20,  // micro-relief in the terrain's shading (terrain.materials.detail)
  // The terrain's shadow of the sun from a height map baked for its direction
  // (terrain/sun_shadow.h; sun.shadow_method = map) instead of a shadow ray.
  kFeatureShadowMap = 1u << 21,
  kFeatureClampEdge =
      1u << 22,  // the border's heights continued beyond the map (terrain.edge = clamp)
  kFeatureScatter = 1u << 23,  // vegetation scattered on the terrain (terrain.scatter)
  // The procedural sky's clouds shade the sun on the ground (sky.clouds.shadows).
  kFeatureCloudShadows = 1u << 24,
  // Every feature of kUberFeatures compiled in, each switched on or off at run time by
  // the Frame block's features (RenderDesc::uberShader, not a scene key): the program
  // that specialization is measured against (terramarch-bench --uber).
  kDebugUberShader = 1u << 25,
  // Some object is repeated (objects[].repeat): the copies' cells and the bound of the
  // copies not evaluated, which every object evaluation would otherwise compute, masked.
  kFeatureRepetition = 1u << 26,
  // With kFeatureScatter: each cell's tree read from the table baked for the terrain
  // (terrain/scatter.h ScatterTable), not drawn and set on the ground at every step of
  // every walk; where the table would be too large (scatterTableFits), it is drawn.
  kFeatureScatterTable = 1u << 27,
};

// Bits 32 and up: the SDF shapes that the scene's objects use, one per SdfType
// (HAS_SDF_SPHERE, ...). The objects' distance (shaders/sdf/scene.glsl copyDistance)
// holds only those: on llvmpipe, a shape compiled in costs whether or not an object has
// it (its code runs masked wherever the SIMD lanes may disagree on the type, as they do
// in the objects' loops; docs/benchmarks.md measures it), so a distance that tested the
// type among all eleven paid for every shape at every step of every object ray.
inline constexpr int kShapeFeatureShift = 32;
static_assert(ids::kSdfTypeCount <= 32, "the shapes must fit the mask's upper half");
constexpr FeatureMask shapeFeature(SdfType type) {
  return FeatureMask(1) << (kShapeFeatureShift + int(type));
}
inline constexpr FeatureMask kShapeFeatures = ((FeatureMask(1) << ids::kSdfTypeCount) - 1)
                                              << kShapeFeatureShift;
// What of the objects' code the objects themselves select: their shapes and repetition.
inline constexpr FeatureMask kObjectCodeFeatures = kShapeFeatures | kFeatureRepetition;

// What a scene may or may not use, which the uber program switches by uniform: each
// feature's code stands in `if (ON_X)` (X its define without HAS_), where ON_X is a
// constant in a specialized program and a test of the uniform mask in the uber one.
inline constexpr FeatureMask kUberFeatures =
    kFeatureShadows | kFeatureFog | kFeatureColourMap | kFeatureMaterialTextures | kFeatureSdf |
    kFeatureAo | kFeatureLights | kFeatureWater | kFeatureSkirt | kFeatureAerialPerspective |
    kFeatureDetail | kFeatureShadowMap | kFeatureClampEdge | kFeatureScatter | kFeatureCloudShadows;

// The features the scene uses, less render.disabledFeatures.
FeatureMask featuresFor(const Scene& scene);
// The program's mask: featuresFor; with render.uberShader, every one of kUberFeatures
// not in render.disabledFeatures (and, where the objects are in, every SDF shape and
// repetition that it does not name), and kDebugUberShader.
FeatureMask programFeatures(const Scene& scene);
// "HAS_SHADOWS 1", ... in a fixed order, then "HAS_SDF_SPHERE 1", ... for the shapes
// (the SdfType name table's names, upper case); the bits not set are not defined at
// all. Then "ON_SHADOWS true" (or false) for each of kUberFeatures; with
// kDebugUberShader, every one of them is defined and its ON_ tests the uniform mask.
std::vector<std::string> featureDefines(FeatureMask mask);

}  // namespace terra
