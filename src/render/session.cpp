#include "render/session.h"

#include <future>

#include "render/prepare_scene.h"
#include "sdf/sdf_scene.h"

namespace terra {

LoadedScene loadSceneAssets(Scene authored, std::optional<TerrainAccel> accel,
                            double plannedSamples) {
  validateObjects(authored);
  LoadedScene l;
  l.plannedSamples = plannedSamples;
  l.sky = loadSkyAsset(authored);
  l.terrain = loadTerrainAsset(authored, accel, plannedSamples);
  l.scene = authored;
  prepareScene(l.scene, l.sky, l.terrain);
  l.authored = std::move(authored);
  return l;
}

LoadedScene loadSceneAssets(const std::string& path, const SceneOverrides& sets,
                            double plannedSamples) {
  return loadSceneAssets(loadScene(path, sets), std::nullopt, plannedSamples);
}

Session::Session(const std::string& scenePath, const SceneOverrides& sets, GLBackend backend) {
  // The assets (the file, the map's decode and pyramid, the sky and its clouds: about
  // 0.5 s for the default scene on an empty cache) load on a worker while this thread
  // opens the GL context and builds the renderer's fixed objects (about 0.1 s): neither
  // needs the other. An error in the scene still wins over one of the context, as when
  // the scene was read first.
  std::future<LoadedScene> assets =
      std::async(std::launch::async, [&] { return loadSceneAssets(scenePath, sets); });
  try {
    ownedContext_ = createHeadlessContext(backend);
    context_ = ownedContext_.get();
    renderer_ = std::make_unique<Renderer>(*context_);
  } catch (...) {
    assets.get();
    throw;
  }
  loaded_ = assets.get();
  renderer_->setTerrain(loaded_.terrain);
  renderer_->setSky(loaded_.sky, loaded_.scene);
}

Session::Session(LoadedScene loaded, GLContext& context)
    : loaded_(std::move(loaded)), context_(&context) {
  renderer_ = std::make_unique<Renderer>(*context_);
  renderer_->setTerrain(loaded_.terrain);
  renderer_->setSky(loaded_.sky, loaded_.scene);
}

// The renderer's GL objects go before the context that owns them.
Session::~Session() {
  renderer_.reset();
}

void Session::setMethod(MarchMethod m) {
  loaded_.authored.render.method = m;
  loaded_.scene.render.method = resolveMarchMethod(m, loaded_.terrain);
  if (!hasAccelFor(loaded_.terrain, loaded_.scene.render.method)) reloadTerrain();
}

void Session::swapHeightmap(const std::string& path) {
  Scene s = loaded_.scene;
  s.terrain.heightmap = path;
  // Auto chooses again on the new map.
  s.render.method = loaded_.authored.render.method;
  TerrainAsset t = loadTerrainAsset(s, std::nullopt, loaded_.plannedSamples);
  s.render.method = resolveMarchMethod(s.render.method, t);
  s.objects = loaded_.authored.objects;
  s.lights = loaded_.authored.lights;
  placeOnGround(s, t.heightfield, t.frame);
  loaded_.scene = std::move(s);
  loaded_.authored.terrain.heightmap = path;
  loaded_.terrain = std::move(t);
  renderer_->setTerrain(loaded_.terrain);
}

void Session::reloadTerrain() {
  swapHeightmap(loaded_.scene.terrain.heightmap);
}

void Session::swapSky(const std::string& path) {
  Scene s = loaded_.scene;
  s.sky.type = SkyType::Cubemap;
  s.sky.cubemap = path;
  s.sky.faces = {};
  SkyAsset sky = loadSkyAsset(s);
  resolveAutoSun(s, sky);
  renderer_->setSky(sky, s);
  loaded_.scene = std::move(s);
  loaded_.sky = std::move(sky);
}

void Session::reloadSky(bool preview) {
  SkyAsset sky = loadSkyAsset(loaded_.scene, preview);
  renderer_->setSky(sky, loaded_.scene);
  loaded_.sky = std::move(sky);
}

}  // namespace terra
