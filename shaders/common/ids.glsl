// Every number that C++ and GLSL must agree on, written once: SDF types and operators,
// material types, material textures, uniform-block and texture binding points, and the
// uniform arrays' capacities. Compiled as GLSL (TM_ID = const int) by every shader that
// includes it, and as C++ (TM_ID = inline constexpr int) by src/core/ids.h, whose enums
// take their values from here and whose name tables are checked against the counts.
// Keep it in the common subset of the two languages: integer constants only.
#ifndef TM_ID
#define TM_ID const int
#endif

// SDF primitive types (objects[].type); the distance functions are in sdf/primitives.glsl.
TM_ID kSdfSphere = 0;
TM_ID kSdfBox = 1;
TM_ID kSdfRoundBox = 2;
TM_ID kSdfTorus = 3;
TM_ID kSdfCapsule = 4;
TM_ID kSdfCylinder = 5;
TM_ID kSdfCone = 6;
TM_ID kSdfHexPrism = 7;
TM_ID kSdfMenger = 8;
TM_ID kSdfMandelbulb = 9;
TM_ID kSdfMandelbox = 10;
TM_ID kSdfTypeCount = 11;

// SDF operators (objects[].op): how an object acts on the group that a union opened.
TM_ID kOpUnion = 0;
TM_ID kOpSubtract = 1;
TM_ID kOpIntersect = 2;
TM_ID kOpSmoothUnion = 3;
TM_ID kOpSmoothSubtract = 4;
TM_ID kOpSmoothIntersect = 5;
TM_ID kOpCount = 6;

// Material types (materials[].type).
TM_ID kMaterialDiffuse = 0;
TM_ID kMaterialMetal = 1;
TM_ID kMaterialEmissive = 2;
TM_ID kMaterialMirror = 3;
TM_ID kMaterialGlass = 4;
TM_ID kMaterialTypeCount = 5;

// Material textures (materials[].texture): none, or one of the terrain's three.
TM_ID kTextureNone = 0;
TM_ID kTextureRock = 1;
TM_ID kTextureGrass = 2;
TM_ID kTextureSnow = 3;
TM_ID kTextureCount = 4;

// What lies beyond the heightmap (terrain.edge).
TM_ID kEdgeVoid = 0;   // nothing: the sky's lower half
TM_ID kEdgeSkirt = 1;  // flat ground at the map's lowest height
TM_ID kEdgeClamp = 2;  // the border's heights continued outwards
TM_ID kEdgeCount = 3;

// Vegetation layers (terrain.scatter, terrain/scatter.glsl): tree shapes, and how many
// layers the frame block holds.
TM_ID kTreeConifer = 0;    // a tall, narrow crown
TM_ID kTreeBroadleaf = 1;  // a round, wide one
TM_ID kTreeKindCount = 2;
TM_ID kMaxScatterLayers = 2;
// The side, in cells, of the blocks whose highest tree tops a walk skips by (terrain/scatter.h
// ScatterTable::blockTops).
TM_ID kScatterBlockCells = 8;

// Which part of the terrain a hit is on: the heightmap's surface, a wall of its box
// (where a ray enters through a side below the border), or the apron beyond it.
TM_ID kTerrainSurface = 0;
TM_ID kTerrainWall = 1;
TM_ID kTerrainApron = 2;
TM_ID kTerrainClamp = 3;  // the ground beyond the map, terrain.edge = clamp

// The id AOV's objectId where the centre ray meets no object (render.aovs id); an object
// gives its group, 0 and up.
TM_ID kAovIdTerrain = -1;
TM_ID kAovIdSky = -2;
TM_ID kAovIdTree = -3;  // a crown of terrain.scatter; materialId is then its layer

// Cone steps a ray takes before it goes on through the max-mip hierarchy
// (terrain/march.glsl, method cone): most rays finish within them.
TM_ID kConeStepsBeforeHierarchy = 128;

// Display transforms (render.tonemap; common/tonemap.glsl).
TM_ID kToneMapAces = 0;
TM_ID kToneMapLinear = 1;
TM_ID kToneMapAgx = 2;
TM_ID kToneMapCount = 3;

// Uniform block binding points.
TM_ID kBindingFrame = 0;
TM_ID kBindingSky = 1;
TM_ID kBindingObjects = 2;
TM_ID kBindingLights = 3;

// Texture units.
TM_ID kUnitHeights = 0;
TM_ID kUnitCones = 1;
TM_ID kUnitSkyCube = 2;
TM_ID kUnitSkySpecular = 3;
TM_ID kUnitDfg = 4;
TM_ID kUnitRock = 5;  // then grass (6) and snow (7)
TM_ID kUnitMaxMip = 8;
TM_ID kUnitSlopes = 9;
TM_ID kUnitColourMap = 10;
TM_ID kUnitMasks = 11;
TM_ID kUnitSunShadow = 12;
TM_ID kUnitCloudShadow = 13;
TM_ID kUnitScatterTable = 14;   // terrain/scatter.h ScatterTable, a layer each
TM_ID kUnitScatterBlocks = 15;  // its blocks' highest tree tops
TM_ID kUnitDisplayInput = 0;    // display.frag's accumulation
TM_ID kUnitDisplayPreview = 1;  // display.frag's stand-in: the last moving frame
TM_ID kUnitPrefilterInput = 0;  // prefilter.frag's one input
TM_ID kUnitReprojectFresh = 0;     // reproject.frag: the interleaved quarter frame
TM_ID kUnitReprojectFreshAux = 1;  // its per-pixel record
TM_ID kUnitReprojectHistory = 2;   // the previous resolved frame, with its distances

// Capacities of the uniform arrays.
TM_ID kMaxSdfObjects = 32;
TM_ID kMaxSdfMaterials = 16;
TM_ID kMaxLights = 8;
// The bands of rows a moving frame traces in turn, each with its own pixel of the block
// (render/reprojection.h; reproject.frag's uOffsets).
TM_ID kReprojectBands = 4;

// The camera's world position reaches the shaders reduced modulo this many material-
// texture tiles (render/frame_setup.cpp, in double), so that float keeps its precision
// far from the origin: every pattern laid out in world x and z must repeat over it.
TM_ID kMaterialFrameTiles = 256;
