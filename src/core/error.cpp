#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace terra {

static std::string joinLocation(std::string_view location, std::string_view what) {
  std::string s =
      location.empty() ? std::string(what) : std::string(location) + ": " + std::string(what);
  // One line, always: the CLI promises a one-line error.
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

InputError::InputError(std::string_view location, std::string_view what)
    : std::runtime_error(joinLocation(location, what)) {}

void checkFailed(const char* expr, const char* file, int line, const std::string& msg) {
  std::fprintf(stderr, "terramarch: internal check failed at %s:%d: %s%s%s\n", file, line, expr,
               msg.empty() ? "" : ": ", msg.c_str());
  std::abort();
}

}  // namespace terra
