// The scene as parsed is what the user wrote; a few of its values depend on the assets
// it names. This is the one step that resolves them, on the CPU, after the assets are
// loaded and before any GPU work, in this order:
//   1. validateObjects (sdf/sdf_scene.h): checks that need the shapes' extents;
//   2. the sky (sky/sky_asset.h), then the terrain (render/terrain_asset.h), loaded
//      from the scene, which they do not change;
//   3. prepareScene: an "auto" method is chosen by the map's size, an "auto" sun takes
//      the sky's brightest direction, then on_ground objects and lights are placed on
//      the terrain.
// Placement reads the authored positions, so a front end that swaps the terrain
// prepares a copy of the authored objects and lights again (render/session.h).
#pragma once

#include "render/terrain_asset.h"
#include "scene/scene.h"
#include "sky/sky_asset.h"

namespace terra {

// Step 3a alone: the direction, intensity and colour of an "auto" sun from the sky (a
// sky swap needs only this). Nothing happens for a sun given in numbers.
void resolveAutoSun(Scene& scene, const SkyAsset& sky);

// Step 3: resolveMarchMethod (render/terrain_asset.h), resolveAutoSun, then
// placeOnGround (sdf/sdf_scene.h).
void prepareScene(Scene& scene, const SkyAsset& sky, const TerrainAsset& terrain);

}  // namespace terra
