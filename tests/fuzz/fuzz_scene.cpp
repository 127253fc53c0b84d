// libFuzzer target: the scene parser with --set overrides. The input is a scene file,
// then optionally a line "--set" and one override per line. Bad input must end in
// InputError (exit 2 for a user); anything else escaping, a crash, a leak or a hang is
// a bug. Corpus: tests/fuzz/corpus/scene.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t marker = input.find("\n--set\n");
  const std::string text = input.substr(0, marker);
  terra::SceneOverrides sets;
  if (marker != std::string::npos) {
    size_t start = marker + 7;
    while (start < input.size()) {
      const size_t end = std::min(input.find('\n', start), input.size());
      sets.push_back(terra::SceneOverride(input.substr(start, end - start), "--set"));
      start = end + 1;
    }
  }
  try {
    const terra::Scene scene = terra::parseScene(text, "fuzz.json", "/nonexistent", sets);
    (void)terra::sceneToJson(scene);  // what parses must write back
  } catch (const terra::InputError&) {
  }
  return 0;
}
