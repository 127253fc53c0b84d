// Every file the project writes goes through here, so that none is ever half-written:
// the bytes go to a temporary file beside the destination, which is renamed over it
// only once complete (rename is atomic within a folder on POSIX file systems). An error
// before the rename leaves the destination as it was and removes the temporary.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace terra {

// Throws InputError naming path when its folder does not exist or cannot be written, or
// path is a folder, a device, a pipe or a socket (which the rename would replace).
void checkOutputPath(const std::string& path);

// Calls write(tmp) to fill a temporary file beside path (with path's extension, so
// that encoders chosen by extension pick the same one), then renames it over path.
// Throws InputError naming path when it cannot be written; what write throws passes
// through, the temporary removed.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write);

// The same for bytes already in memory (text, JSON).
void writeFileAtomically(const std::string& path, std::string_view bytes);

// A cache entry: created with its folder, atomically, and never an error. A cache that
// cannot be written only costs time on the next run. Returns whether it was written.
bool writeCacheFile(const std::string& path, const void* data, size_t bytes);
// Reads exactly bytes from a cache entry; false when it is absent, short or unreadable.
bool readCacheFile(const std::string& path, void* data, size_t bytes);

// Where caches live: $TERRAMARCH_CACHE_DIR, else $XDG_CACHE_HOME/terramarch, else
// ~/.cache/terramarch, else the system's temporary folder.
std::string cacheDirectory();

}  // namespace terra
