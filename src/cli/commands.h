// The terramarch command-line front end. Thin: parsing and reporting only; all work
// is in the renderer library.
#pragma once

#include <string>
#include <vector>

namespace terra::cli {

// Returns the process exit status (0 ok, 1 internal failure, 2 bad input).
int run(const std::vector<std::string>& args);

}  // namespace terra::cli
