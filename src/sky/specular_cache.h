// The on-disk cache of a sky's GGX-prefiltered specular chain (prefiltering is a GPU
// pass, shaders/sky/prefilter.frag, that costs far more than reading it back): every
// level of every face, RGBA half floats as GL returns them, keyed by the sky's content
// hash, the chain's face size and the prefilter's settings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace terra {

inline constexpr int kSpecularSize = 128;         // face edge of the prefiltered chain, mip 0
inline constexpr int kPrefilterSamples = 128;     // GGX samples per texel
inline constexpr uint32_t kPrefilterVersion = 2;  // 2: from the smoothed cube (setSky)

// Levels of a chain of faces size pixels wide: down to 4x4 faces, below which the GGX
// lobe of roughness 1 is wider than a texel anyway.
int specularLevels(int size);
// Half floats in the whole chain: levels x 6 faces x RGBA.
size_t specularChainHalfs(int size, int levels);

std::string specularCachePath(uint64_t skyHash, int size);
// True when the cache held a chain of exactly data.size() halfs (data is then filled).
bool readSpecularCache(const std::string& path, std::vector<uint16_t>& data);
void writeSpecularCache(const std::string& path, const std::vector<uint16_t>& data);

}  // namespace terra
