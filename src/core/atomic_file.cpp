#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

// A hidden name beside the destination, unique to this process and call, ending in the
// destination's extension.
std::string temporaryPathFor(const std::string& path) {
  fs::path p(path);
  std::random_device rd;
  char tag[32];
  std::snprintf(tag, sizeof tag, ".tmp%d-%08x", int(getpid()), unsigned(rd()));
  // Appended piece by piece: GCC 12 misreports "." + std::string&& as an overlapping
  // copy (-Wrestrict).
  std::string name = ".";
  name += p.stem().string();
  name += tag;
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

void writeBytes(const std::string& tmp, const void* data, size_t bytes) {
  std::ofstream out(tmp, std::ios::binary);
  if (out) out.write(static_cast<const char*>(data), std::streamsize(bytes));
  out.close();
  if (!out) throw std::ios_base::failure("write failed");
}

}  // namespace

void checkOutputPath(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(path, "output folder '" + parent.string() + "' does not exist");
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw InputError(path, "output path is a folder");
  // A device, pipe or socket would be replaced by the rename, not written to.
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(path, "output path is not a regular file (a device, pipe or socket)");
  const std::string folder = parent.empty() ? "." : parent.string();
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path, "output folder '" + folder + "' is not writable");
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write) {
  checkOutputPath(path);
  const std::string tmp = temporaryPathFor(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, "cannot write output: " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    try {
      writeBytes(tmp, bytes.data(), bytes.size());
    } catch (const std::ios_base::failure&) {
      throw InputError(path, "cannot write file");
    }
  });
}

bool writeCacheFile(const std::string& path, const void* data, size_t bytes) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  try {
    writeFileAtomically(path, [&](const std::string& tmp) { writeBytes(tmp, data, bytes); });
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

bool readCacheFile(const std::string& path, void* data, size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  return in && in.read(static_cast<char*>(data), std::streamsize(bytes)) &&
         in.peek() == std::char_traits<char>::eof();
}

std::string cacheDirectory() {
  if (const char* d = std::getenv("TERRAMARCH_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return (fs::path(x) / "terramarch").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (fs::path(home) / ".cache" / "terramarch").string();
  return (fs::temp_directory_path() / "terramarch-cache").string();
}

}  // namespace terra
