#include "core/data_dir.h"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace terra {

std::string executableDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string dataDirectory(const char* envVar, const std::string& installSubdir,
                          const std::string& sourceDir) {
  if (const char* d = std::getenv(envVar); d && *d) return d;
  const std::string exeDir = executableDirectory();
  if (!exeDir.empty()) {
    const fs::path installed =
        fs::path(exeDir).parent_path() / "share" / "terramarch" / installSubdir;
    std::error_code ec;
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return sourceDir;
}

}  // namespace terra
