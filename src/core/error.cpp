#include "core/error.h"

#include "core/input_file.h"

#include <cstdio>
#include <cstdlib>

namespace terra {

static std::string joinLocation(std::string_view location, std::string_view what) {
  // Paths and values may be anything a user typed (a 200 MB path): cut in the middle.
  const std::string where = shortenForMessage(std::string(location), 400);
  const std::string says = shortenForMessage(std::string(what), 600);
  std::string s = where.empty() ? says : where + ": " + says;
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
