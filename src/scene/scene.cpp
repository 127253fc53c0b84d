#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/input_file.h"
#include "scene/json_reader.h"

namespace fs = std::filesystem;

namespace terra {

std::string materialTextureDir() {
  return (fs::path(dataDirectory("TERRAMARCH_TEXTURE_DIR", "textures", TERRAMARCH_TEXTURE_DIR)) /
          "materials")
      .string();
}

bool usesMaterialTextures(const Scene& s) {
  if (!s.terrain.albedo) return true;
  return std::any_of(s.materials.begin(), s.materials.end(),
                     [](const MaterialDesc& m) { return m.texture != MaterialTexture::None; });
}

std::string Scene::keyLocation(const std::string& key) const {
  return terra::keyLocation(file, keyOrigins, key);
}

double LightDesc::effectiveRange() const {
  if (rangeMetres > 0.0) return rangeMetres;
  const double peak = intensity * std::max({colour.x, colour.y, colour.z});
  return std::max(std::sqrt(peak / 1e-3), 1e-3);
}

Scene loadScene(const std::string& path, const SceneOverrides& sets) {
  checkInputFile(path, "scene file", kMaxSceneFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string base = fs::path(path).parent_path().string();
  return parseScene(ss.str(), path, base.empty() ? "." : base, sets);
}

}  // namespace terra
