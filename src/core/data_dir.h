// Where the program's own data lives (shaders, the material textures): an environment
// variable first; else beside an installed binary, in the FHS place
// <prefix>/share/terramarch/<sub> for <prefix>/bin/<binary>; else the source tree it
// was built from. So an installed terramarch runs with no source tree, and a build-tree
// one runs from its sources.
#pragma once

#include <string>

namespace terra {

std::string dataDirectory(const char* envVar, const std::string& installSubdir,
                          const std::string& sourceDir);

// The folder of the running executable (/proc/self/exe), or "" where it cannot be told.
std::string executableDirectory();

}  // namespace terra
