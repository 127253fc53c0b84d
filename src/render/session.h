// The one way every front end (the CLI, the bench, the viewer) loads a scene and gets
// a renderer for it: scene -> checks -> sky -> terrain -> prepared scene, all on the CPU
// so that bad input fails with InputError before any GL context exists; then the
// context and a renderer holding the uploaded assets (render/prepare_scene.h has the
// order and why).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gl/context.h"
#include "render/renderer.h"
#include "render/terrain_asset.h"
#include "scene/scene.h"
#include "sky/sky_asset.h"

namespace terra {

struct LoadedScene {
  Scene authored;  // as parsed: objects and lights where the file put them
  Scene scene;     // prepared: the auto sun resolved, on_ground objects and lights placed
  SkyAsset sky;
  TerrainAsset terrain;
  double plannedSamples = kOneImage;  // the work it was loaded for (render/terrain_asset.h)
};

// Parses path with the --set overrides, validates, loads the assets and prepares.
// plannedSamples: the work the scene is loaded for, which decides whether an auto
// method bakes a cone map (render/terrain_asset.h).
LoadedScene loadSceneAssets(const std::string& path, const SceneOverrides& sets = {},
                            double plannedSamples = kOneImage);
// The same for a scene already parsed, with the terrain's acceleration data as accel
// asks (by default what its method needs).
LoadedScene loadSceneAssets(Scene authored, std::optional<TerrainAccel> accel = std::nullopt,
                            double plannedSamples = kOneImage);

// A loaded scene and a renderer with its assets uploaded. Not movable: the renderer
// points into the terrain asset held here.
class Session {
 public:
  // Headless: loads everything, then creates a context of the backend.
  Session(const std::string& scenePath, const SceneOverrides& sets, GLBackend backend);
  // On a context that the caller made current and keeps alive (the viewer's window,
  // the bench's one context for every shot).
  Session(LoadedScene loaded, GLContext& context);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  Scene& scene() { return loaded_.scene; }
  const Scene& scene() const { return loaded_.scene; }
  const SkyAsset& sky() const { return loaded_.sky; }
  const TerrainAsset& terrain() const { return loaded_.terrain; }
  Renderer& renderer() { return *renderer_; }
  GLContext& context() { return *context_; }

  // The march method, auto included (resolved on the current map), loading the
  // acceleration data it needs. On InputError the old data stays.
  void setMethod(MarchMethod m);
  // Live swaps. Each loads on the CPU first; on InputError the old data stays.
  // A new heightmap re-places the authored on_ground objects and lights on it.
  void swapHeightmap(const std::string& path);
  // A cubemap sky from a folder or image; an auto sun is found in it again.
  void swapSky(const std::string& path);
  // The scene's own sky again, after a change that it depends on (the sun of a
  // procedural sky); a preview is quick and leaves out the clouds (loadSkyAsset).
  void reloadSky(bool preview = false);
  // The terrain again for the scene's current method (the cone map, when switched to).
  void reloadTerrain();

 private:
  LoadedScene loaded_;
  std::unique_ptr<GLContext> ownedContext_;
  GLContext* context_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace terra
