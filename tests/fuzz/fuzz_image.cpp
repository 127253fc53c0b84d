// libFuzzer target: the heightmap and sky loaders on whatever bytes a file holds. The
// first byte picks the format the bytes are named as (PNG, EXR, TIFF, HDR, JPEG, raw
// 16-bit, raw float); the rest is the file, loaded as a heightmap and as an
// equirectangular sky. Bad input must end in InputError. Corpus: tests/fuzz/corpus/image.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.h"
#include "scene/scene.h"
#include "sky/sky_asset.h"
#include "terrain/heightfield.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {"png", "exr", "tif", "hdr", "jpg", "r16", "r32"};
  const char* ext = kExtensions[data[0] % 7];
  const std::string path = "/tmp/terramarch-fuzz-" + std::to_string(getpid()) + "." + ext;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  try {
    terra::Heightfield hf = terra::loadHeightfield(path);
    (void)hf;
  } catch (const terra::InputError&) {
  }
  if (std::string(ext) != "r16" && std::string(ext) != "r32") {
    try {
      terra::Scene scene;
      scene.sky.type = terra::SkyType::Cubemap;
      scene.sky.cubemap = path;
      scene.sky.maxFaceSize = 16;  // keep each run short: the resampling is not the target
      (void)terra::loadSkyAsset(scene);
    } catch (const terra::InputError&) {
    }
  }
  std::remove(path.c_str());
  return 0;
}
