// Content hashing for on-disk caches (cone maps, prefiltered skies): FNV-1a 64-bit.
// Not cryptographic; it only has to tell different heightmaps apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace terra {

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t seed = 0xcbf29ce484222325ull);
std::string hex64(uint64_t v);

}  // namespace terra
