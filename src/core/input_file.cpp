#include "core/input_file.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

// "a scene file", "an image file".
std::string withArticle(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}

}  // namespace

void checkInputFile(const std::string& path, const std::string& noun, uintmax_t maxBytes,
                    const std::string& missing) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    if (ec == std::errc::too_many_symbolic_link_levels)
      throw InputError(path, "too many levels of symbolic links");
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      throw InputError(path, "cannot open " + noun + ": " + ec.message());
    throw InputError(path, missing.empty() ? "no such " + noun : missing);
  }
  if (fs::is_directory(st)) throw InputError(path, "is a folder, expected " + withArticle(noun));
  if (!fs::is_regular_file(st))
    throw InputError(
        path, "is not a regular file (a device, pipe or socket), expected " + withArticle(noun));
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot open " + noun + ": " + ec.message());
  if (size > maxBytes)
    throw InputError(path, noun + " of " + std::to_string(size) + " bytes is larger than the " +
                               std::to_string(maxBytes) + " accepted");
}

std::string shortenForMessage(const std::string& s, size_t maxChars) {
  if (s.size() <= maxChars) return s;
  const size_t keep = maxChars / 2;
  return s.substr(0, keep) + "…" + s.substr(s.size() - keep) + " (" + std::to_string(s.size()) +
         " characters)";
}

}  // namespace terra
