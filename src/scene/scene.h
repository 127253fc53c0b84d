// The scene description: what the renderer draws, as read from a JSON scene file
// (comments allowed) plus command-line overrides. Every key, with its unit and
// default, is documented in docs/scene-format.md.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/ids.h"
#include "core/tonemap.h"
#include "scene/camera_path.h"

namespace terra {

// Every enum of the scene format has one name table, in scene/enums.h, which the parser,
// the scene writer and the viewer share. Enums that the shaders see take their values
// from core/ids.h (shaders/common/ids.glsl).

// Auto: chosen when the terrain is loaded, by whether a cone map is cached or worth its
// bake (resolveMarchMethod, render/terrain_asset.h); nothing downstream of that sees it.
enum class MarchMethod { Cone, Pom, Linear, MaxMip, Relaxed, RelaxedBinary, Auto };

struct CameraDesc {
  glm::dvec3 position{0.0, 300.0, 0.0};  // metres, world space (y up)
  double yawDeg = 0.0;    // degrees; 0 looks along -z ("north"), 90 along +x ("east")
  double pitchDeg = 0.0;  // degrees; positive looks up
  bool hasLookAt = false;
  glm::dvec3 lookAt{0.0};  // metres; overrides yaw and pitch when given
  double fovYDeg = 50.0;   // degrees, vertical field of view
  // A path of keyframes (scene/camera_path.h): when given, position and lookAt are the
  // path's at timeSeconds (the reader evaluates it).
  std::vector<CameraKey> path;
  double timeSeconds = 0.0;
};

// Raw heightmaps (.r16, .raw: 16-bit unsigned; .r32: 32-bit float), as Unity, Unreal,
// Gaea and World Machine write them: samples row by row, no header.
enum class ByteOrder { Little, Big };
struct RawLayout {
  glm::ivec2 size{0, 0};  // samples; (0, 0): inferred from the file's size when square
  ByteOrder byteOrder = ByteOrder::Little;
};

// What lies beyond the heightmap's edge. Either way a ray entering the map's box
// through a side, below the border's height, meets a wall down to the map's lowest point.
enum class TreeKind { Conifer = ids::kTreeConifer, Broadleaf = ids::kTreeBroadleaf };

// One layer of vegetation scattered on the terrain (terrain/scatter.glsl): at most one
// tree per cell of a world-aligned grid, jittered within it, on suitable ground.
inline constexpr size_t kMaxScatterLayers = size_t(ids::kMaxScatterLayers);
struct ScatterLayerDesc {
  TreeKind kind = TreeKind::Conifer;
  double spacingMetres = 12.0;            // the grid's cell: about the distance between trees
  double density = 0.7;                   // the chance that a suitable cell holds a tree, [0, 1]
  double heightMetres = 16.0;             // a tree's height, ground to crown top
  double crownWidthMetres = 0.0;          // the crown's diameter; 0: by kind (0.4 / 0.7 x height)
  double variation = 0.3;                 // sizes vary by +- this fraction
  glm::dvec3 colour{0.045, 0.085, 0.03};  // the foliage's albedo, linear
  int seed = 1;
  double maxSlope = 0.8;                 // metres per metre: none on steeper ground
  glm::dvec2 altitudeMetres{-1e6, 1e6};  // world heights between which they grow
  // The crown's diameter this layer uses.
  double crownWidth() const {
    return crownWidthMetres > 0.0 ? crownWidthMetres
                                  : heightMetres * (kind == TreeKind::Conifer ? 0.4 : 0.7);
  }
};

enum class TerrainEdge { Void = ids::kEdgeVoid, Skirt = ids::kEdgeSkirt, Clamp = ids::kEdgeClamp };

// How the terrain's shape drives its materials (terrain.materials.*; the rules are
// documented in docs/scene-format.md). Strengths are 0 (off) ... 1.
struct MaterialRules {
  double snowLine = 0.74;  // fraction of the map's height range where snow starts on flat ground
  double strata = 0.35;    // rock banding on cliffs
  double wetness = 0.5;    // darker, greener ground where flow gathers
  double scree = 0.5;      // scree where slopes turn concave at the feet of cliffs
  double colourVariation = 0.6;  // patches of colour in rock and ground, streaks down steep rock
  // Micro-relief below the heightmap's resolution, in the shading only: the slope of its
  // bumps (0 = none, compiled out; up to 1).
  double detail = 0.2;
};

struct TerrainDesc {
  std::string heightmap;  // resolved path; empty means a flat plane at height_range.x
  RawLayout raw;          // how to read a raw heightmap (unused for image files)
  glm::dvec2 sizeMetres{4000.0, 4000.0};     // world extent along x and z
  glm::dvec2 centreMetres{0.0, 0.0};         // world x,z of the heightmap's centre
  glm::dvec2 heightRangeMetres{0.0, 600.0};  // world height of sample value 0 and 1
  // Whether the scene gave size and height_range: a georeferenced DEM brings its own
  // otherwise (TerrainFrame::from).
  bool sizeGiven = false, heightRangeGiven = false;
  std::optional<glm::dvec3> albedo;       // constant albedo instead of the slope/height palette
  TerrainEdge edge = TerrainEdge::Skirt;  // beyond the map: flat ground at its lowest height
  MaterialRules materials;
  double textureScaleMetres = 24.0;             // metres covered by one tile of a material texture
  std::array<std::string, 3> materialTextures;  // rock, grass, snow (resolved paths)
  // An orthophoto or satellite image draped over the map (resolved path; empty: none):
  // sRGB, any format OIIO reads, one texel per cell, so the image spans the map from
  // its first sample to its last (as the Puget Sound texture is cut).
  std::string colourMap;
  double colourMapWeight = 1.0;  // 0: the slope/height palette alone; 1: the image's colour
  // Water: a plane at this world height over everything below it (none when unset).
  std::optional<double> waterLevelMetres;
  glm::dvec3 waterAbsorptionPerMetre{0.30, 0.07, 0.05};  // 1/m per channel: clear coastal water
  glm::dvec3 waterColour{0.015, 0.045, 0.055};  // albedo of the water body's single scattering
  double waveStrength = 1.0;                    // slope of the small waves; 0 is a mirror
  // Vegetation (terrain/scatter.glsl), traced out to scatterDistanceMetres from the eye;
  // beyond, the ground takes the colour the trees average to.
  std::vector<ScatterLayerDesc> scatter;
  double scatterDistanceMetres = 1200.0;
};

// How the terrain shadows the sun: a height map baked for the sun's direction
// (terrain/sun_shadow.h), one lookup per point, or an exact shadow ray through the
// terrain intersector per point.
enum class ShadowMethod { Map, Ray };

struct SunDesc {
  glm::dvec3 direction{0.4, 0.5, -0.6};  // towards the sun, normalised on read
  bool autoDirection = false;            // "auto": found from the sky's brightest region
  glm::dvec3 colour{1.0, 0.95, 0.85};    // linear RGB
  double intensity = 3.0;                // irradiance scale (radiance units)
  // "auto": measured in the sky image (sky/cubemap.h estimateSun), in balance with it.
  bool autoIntensity = false, autoColour = false;
  // The sun's light at the ground is what the atmosphere (sky/atmosphere.h) leaves of
  // colour x intensity along its direction, as seen from sea level: red and dim at sunset.
  bool throughAtmosphere = false;
  bool shadows = true;
  ShadowMethod shadowMethod = ShadowMethod::Map;  // for the terrain's shadow of the sun
  // Angular radius whose penumbra the objects' soft shadows imitate, degrees (0 = hard).
  // Wider than the real sun's 0.27 by default, for a softer look.
  double shadowAngularRadiusDeg = 4.8;
};

enum class SkyType { Procedural, Gradient, Cubemap };

// The largest face sky.max_face_size allows, pixels.
inline constexpr int kMaxSkyFaceSize = 8192;

// A layer of clouds in the procedural sky (sky/clouds.h), rendered into the sky cube with
// it: a frame pays nothing for them, and the image-based lighting sees them.
struct CloudsDesc {
  double coverage = 0.0;             // fraction of the sky covered: 0 none, 1 overcast
  double altitudeMetres = 1500.0;    // the layer's base above sea level
  double thicknessMetres = 1000.0;   // from the base to the highest tops
  double scaleMetres = 3000.0;       // size of the largest clouds
  double density = 1.0;              // extinction scale: 1 is a cumulus's 0.03 per metre
  glm::dvec2 windOffsetMetres{0.0};  // shifts the pattern along x and z (frame by frame)
  bool shadows = true;               // the layer shades the sun on the ground (sky/clouds.h)
  bool any() const { return coverage > 0.0 && density > 0.0; }
  // Every number that shapes the layer, for the keys of what is baked from it.
  std::array<double, 7> shapeKey() const {
    return {coverage, altitudeMetres,     thicknessMetres,   scaleMetres,
            density,  windOffsetMetres.x, windOffsetMetres.y};
  }
};

struct SkyDesc {
  SkyType type = SkyType::Procedural;
  std::string cubemap;               // resolved path: a folder of faces, or one image
  std::array<std::string, 6> faces;  // resolved paths in GL order, when given as a list
  double rotationDeg = 0.0;          // degrees, about +y, applied to the whole sky
  int maxFaceSize = 1024;       // pixels; larger inputs are downsampled (up to kMaxSkyFaceSize)
  int resolution = 128;         // pixels, face size of the procedural and gradient skies
  double turbidity = 2.0;       // procedural: aerosol amount (Mie scale), 1 = clean air
  std::optional<bool> sunDisc;  // draw the sun's disc; default on for procedural/gradient
  glm::dvec3 zenith{0.18, 0.34, 0.62};   // linear RGB radiance
  glm::dvec3 horizon{0.62, 0.72, 0.82};  // linear RGB radiance
  glm::dvec3 ground{0.22, 0.2, 0.18};    // linear RGB radiance below the horizon
  double intensity = 1.0;
  CloudsDesc clouds;  // procedural sky only
};

// Aerial perspective: the clear-sky atmosphere of sky/atmosphere.h between the eye and
// every surface, Rayleigh and Mie (sky.turbidity), over world heights as altitudes
// above sea level.
struct AtmosphereDesc {
  bool aerialPerspective = true;
  double density = 1.0;  // scales both coefficients: 0 is a vacuum, 4 a hazy day
};

struct FogDesc {
  double densityPerMetre = 0.0;        // 1/m, extinction at height 0
  double heightFalloffMetres = 800.0;  // metres, e-folding height of the density
  glm::dvec3 colour{0.62, 0.7, 0.8};   // linear RGB in-scattered radiance
};

// SDF objects (shaders/sdf/primitives.glsl). Parameters by type, in metres before scale:
//   sphere: radius; box: size = full extents; round_box: size, rounding = edge radius;
//   torus: radius = ring radius, tube = tube radius; capsule/cylinder: radius, height =
//   full height; cone: radius = bottom radius, topRadius, height = full height;
//   hex_prism: radius = distance from axis to a flat side, height = full length (along
//   local z); menger (the cube [-1, 1]^3), mandelbulb (radius about 1.2), mandelbox
//   (about [-6, 6]^3): sized by scale alone; iterations = levels or iterations.
inline constexpr size_t kMaxSdfObjects = size_t(ids::kMaxSdfObjects);  // uniform array size
// shaders/sdf/scene.glsl keeps the groups a shadow ray or AO sample may meet in a uint.
static_assert(kMaxSdfObjects <= 32, "the candidate groups must fit a 32-bit mask");

enum class SdfType {
  Sphere = ids::kSdfSphere,
  Box = ids::kSdfBox,
  RoundBox = ids::kSdfRoundBox,
  Torus = ids::kSdfTorus,
  Capsule = ids::kSdfCapsule,
  Cylinder = ids::kSdfCylinder,
  Cone = ids::kSdfCone,
  HexPrism = ids::kSdfHexPrism,
  Menger = ids::kSdfMenger,
  Mandelbulb = ids::kSdfMandelbulb,
  Mandelbox = ids::kSdfMandelbox,
};
enum class SdfOp {
  Union = ids::kOpUnion,
  Subtract = ids::kOpSubtract,
  Intersect = ids::kOpIntersect,
  SmoothUnion = ids::kOpSmoothUnion,
  SmoothSubtract = ids::kOpSmoothSubtract,
  SmoothIntersect = ids::kOpSmoothIntersect,
};

struct SdfObjectDesc {
  SdfType type = SdfType::Sphere;
  SdfOp op = SdfOp::Union;      // union opens a group; any other op acts on the open group
  double blendMetres = 0.0;     // smooth operators' blend radius
  glm::dvec3 position{0.0};     // metres, world; y is replaced when onGround
  glm::dvec3 rotationDeg{0.0};  // yaw (about y), pitch (about x), roll (about z), degrees
  double scale = 1.0;
  glm::dvec3 size{1.0};          // box and round box: full extents, metres
  double radiusMetres = 1.0;     // sphere, torus ring, capsule, cylinder, cone base, hex prism
  double heightMetres = 2.0;     // capsule, cylinder, cone, hex prism: full length
  double topRadiusMetres = 0.0;  // cone
  double tubeMetres = 0.25;      // torus: the tube's radius
  double roundingMetres = 0.1;   // round box: the edges' radius
  int iterations = 0;            // fractals: 0 = the type's default
  int material = 0;              // index into Scene::materials
  bool onGround = false;         // rest the lowest point on the terrain at x, z
  // Finite domain repetition along the world axes: count copies per axis, spacing apart
  // (metres), centred on position. A count of 1 leaves that axis alone.
  glm::ivec3 repeatCount{1};
  glm::dvec3 repeatSpacingMetres{0.0};
  bool repeated() const { return repeatCount.x * repeatCount.y * repeatCount.z > 1; }
};

// Point and spot lights (lighting/lights.glsl). Radiant intensity falls off as 1/d^2,
// windowed to reach zero at range (Karis 2013), so that a light costs nothing beyond it.
inline constexpr size_t kMaxLights = size_t(ids::kMaxLights);  // uniform array size
enum class LightType { Point, Spot };

struct LightDesc {
  LightType type = LightType::Point;
  glm::dvec3 position{0.0};              // metres, world
  glm::dvec3 colour{1.0};                // linear RGB, scales intensity
  double intensity = 100.0;              // radiance x m^2: the radiance of a unit reflector at 1 m
  double rangeMetres = 0.0;              // 0 = where the unwindowed falloff drops to 1e-3
  double radiusMetres = 0.1;             // the emitter's size: sets the soft shadows' penumbra
  glm::dvec3 direction{0.0, -1.0, 0.0};  // spot: unit axis
  double outerAngleDeg = 30.0;           // spot: half angle where the light ends
  double innerAngleDeg = 20.0;           // spot: half angle where the fall-off begins
  bool onGround = false;                 // position.y is a height above the terrain
  double effectiveRange() const;
};

inline constexpr size_t kMaxMaterials = size_t(ids::kMaxSdfMaterials);  // uniform array size
enum class MaterialType {
  Diffuse = ids::kMaterialDiffuse,
  Metal = ids::kMaterialMetal,
  Emissive = ids::kMaterialEmissive,
  Mirror = ids::kMaterialMirror,
  Glass = ids::kMaterialGlass,
};
// One of the terrain's material textures, mapped onto an object.
enum class MaterialTexture {
  None = ids::kTextureNone,
  Rock = ids::kTextureRock,
  Grass = ids::kTextureGrass,
  Snow = ids::kTextureSnow,
};

struct MaterialDesc {
  std::string name;
  MaterialType type = MaterialType::Diffuse;
  glm::dvec3 albedo{0.8};    // diffuse albedo, or metal F0 colour
  double roughness = 0.5;    // perceptual, 0-1 (metal)
  glm::dvec3 emission{0.0};  // radiance (emissive)
  double ior = 1.5;          // glass: index of refraction
  // Diffuse: one of the terrain's material textures, mapped biplanar in the object's
  // own frame, textureTileMetres per repeat.
  MaterialTexture texture = MaterialTexture::None;
  double textureTileMetres = 2.0;
};

// Arbitrary output variables, written as channels of the EXR beside the colour (the CLI's
// --aov): depth along the ray, normal, camera-relative position, march steps, object and
// material ids, albedo. Z, P and steps come from the record every render keeps; N, ids
// and albedo need the shader's AOV outputs (HAS_AOV), compiled in only when asked for.
enum class Aov { Z, N, P, Steps, Id, Albedo, Samples };
inline constexpr int kAovCount = 7;
using AovMask = unsigned;
inline constexpr AovMask aovBit(Aov a) {
  return 1u << unsigned(a);
}

struct RenderDesc {
  int width = 960;
  int height = 540;
  int spp = 4;
  // The index of the first sample (its jitter and its random numbers): renders of
  // disjoint ranges [firstSample, firstSample + spp) are independent estimates, and their
  // mean is the render of the union (a render split over machines; an unbiased
  // reference). Sample 0 is the pixel's centre.
  int firstSample = 0;
  // Adaptive sampling (render/adaptive.h): a pixel stops once the standard error of its
  // mean luminance is below this fraction of it; spp is then the cap. 0 = off.
  double noiseThreshold = 0.0;
  // Edge-adaptive antialiasing (render/adaptive.h stopSmooth): after the first sample, a
  // pixel takes the rest of spp only where its neighbourhood's displayed values differ
  // by more than this (display units, [0, 1] per channel). 0 = off.
  double aaContrast = 0.01;
  MarchMethod method = MarchMethod::Auto;
  int steps = 0;  // iteration budget; 0 means the method's default (marchBudget, frame_setup.h)
  int binarySteps = 8;    // relaxed_binary: bisections of the last relaxed step
  double exposure = 0.0;  // stops
  // Headless output: add the stops that bring the log-average luminance to middle grey
  // (autoExposureStops, core/tonemap.h); exposure then compensates.
  bool autoExposure = false;
  ToneMap toneMap = ToneMap::Aces;
  int tileSize = 512;  // pixels; smaller tiles leave llvmpipe threads idle at each finish
  int anisotropy = 1;  // maximum anisotropic filtering of material textures, 1-16
  int maxDepth = 4;    // reflection/refraction bounces
  bool ao = true;      // ambient occlusion
  // Checks, not looks. objectBounds = false traces the objects without any of their
  // bounding accelerations (scene and group boxes, cheap distance bounds, the AO and
  // shadow culls): the image must not change. debugNan paints every non-finite sample
  // magenta.
  bool objectBounds = true;
  bool debugNan = false;
  AovMask aovs = 0;  // render.aovs
  // Features to compile out although the scene uses them (render/features.h bits; not a
  // scene key): the bench's profile measures each one's cost this way.
  uint64_t disabledFeatures = 0;
  // Every feature compiled in and switched at run time (render/features.h
  // kDebugUberShader; not a scene key): the bench's --uber measures specialization so.
  bool uberShader = false;
};

struct Scene;
// Whether the terrain's rock/grass/snow textures are needed: by the terrain's palette or
// by a textured material.
bool usesMaterialTextures(const Scene& scene);

struct Scene {
  std::string file;  // the scene file, as given
  // Key paths set on the command line, and how ("--set key"): errors found after parsing
  // name the --set rather than the file (keyLocation).
  std::map<std::string, std::string> keyOrigins;
  std::string name;
  CameraDesc camera;
  TerrainDesc terrain;
  SunDesc sun;
  SkyDesc sky;
  FogDesc fog;
  AtmosphereDesc atmosphere;
  RenderDesc render;
  std::vector<MaterialDesc> materials;
  std::vector<SdfObjectDesc> objects;
  std::vector<LightDesc> lights;

  // "FILE: key" or "--set key: key", as the parser's own errors name a key.
  std::string keyLocation(const std::string& key) const;
};

// The scene as JSON that parseScene reads back to the same Scene (paths absolute):
// what the viewer writes when it saves a shot.
std::string sceneToJson(const Scene& scene);

// The project's material textures: $TERRAMARCH_TEXTURE_DIR/materials, else an installed
// binary's share/terramarch/textures/materials, else the source tree's (core/data_dir.h).
std::string materialTextureDir();

// One override of a scene key, "key.path=value" or "objects[2].radius=value" (a --set,
// or an option that stands for one); origin is how errors name it: empty for "--set
// key.path", else the option ("--spp").
struct SceneOverride {
  std::string assignment;
  std::string origin;
  SceneOverride(std::string a, std::string o = "")
      : assignment(std::move(a)), origin(std::move(o)) {}
  SceneOverride(const char* a) : assignment(a) {}
};
using SceneOverrides = std::vector<SceneOverride>;

// Reads a scene file and applies overrides. Throws InputError naming the file or the
// --set and the key path for anything wrong.
Scene loadScene(const std::string& path, const SceneOverrides& sets = {});
// The same from text already in memory (tests); relative paths resolve against baseDir.
Scene parseScene(const std::string& text, const std::string& fileLabel, const std::string& baseDir,
                 const SceneOverrides& sets = {}, std::set<std::string>* knownKeys = nullptr);

}  // namespace terra
