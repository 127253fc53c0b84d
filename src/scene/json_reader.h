// A checked reader over a JSON scene document. Every lookup is by dotted key path
// ("terrain.height_range"); wrong types and out-of-range values throw InputError naming
// the file (or the --set that supplied the value) and the key path. Keys the reader was
// never asked about are reported as unknown by finish(), so the set of valid keys is
// exactly the set the parser reads: there is no second list to keep in sync.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace terra {

class JsonReader {
 public:
  // origins maps key paths set from the command line to how they were set ("--set k=v").
  JsonReader(const nlohmann::json& root, std::string file,
             std::map<std::string, std::string> origins = {});

  bool has(const std::string& path) const;
  double number(const std::string& path, double def, double lo = -1e300, double hi = 1e300);
  int integer(const std::string& path, int def, int lo, int hi);
  bool boolean(const std::string& path, bool def);
  std::string string(const std::string& path, const std::string& def);
  std::string choice(const std::string& path, const std::string& def,
                     const std::vector<std::string>& allowed);
  glm::dvec2 vec2(const std::string& path, glm::dvec2 def, double lo = -1e300, double hi = 1e300);
  glm::dvec3 vec3(const std::string& path, glm::dvec3 def, double lo = -1e300, double hi = 1e300);
  // The value if it is a string (and the key is known either way); for keys that take a
  // string or another type ("auto" or [x, y, z]).
  std::optional<std::string> stringIfString(const std::string& path);
  // An array of exactly n strings (any number with kAnyLength), or an empty vector when
  // absent.
  static constexpr size_t kAnyLength = size_t(-1);
  std::vector<std::string> strings(const std::string& path, size_t n);
  // Arrays of objects: the length of the array at path (0 when absent); elements are
  // then read as "path[i].key". Known keys are recorded as "path[].key". More than
  // maxCount elements fail as "at most maxCount <noun>, got n".
  size_t objectArray(const std::string& path, size_t maxCount = kAnyLength,
                     const std::string& noun = "elements");
  // Declares an object-valued key (a section) so that its presence is not "unknown".
  void section(const std::string& path);

  // Where a key's value came from: the scene file, or a --set.
  std::string location(const std::string& path) const;
  bool fromCommandLine(const std::string& path) const;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const;

  // Throws for the first key present in the document that nothing asked for.
  void finish() const;
  const std::set<std::string>& knownKeys() const { return known_; }
  const std::string& file() const { return file_; }

 private:
  const nlohmann::json* find(const std::string& path) const;
  void checkUnknown(const nlohmann::json& node, const std::string& prefix) const;

  const nlohmann::json& root_;
  std::string file_;
  std::map<std::string, std::string> origins_;
  std::set<std::string> known_;
};

std::string jsonTypeName(const nlohmann::json& v);
// Parses text (comments allowed) that must hold a JSON object; malformed JSON or another
// top-level type throws InputError naming fileLabel.
nlohmann::json parseJsonObject(const std::string& text, const std::string& fileLabel);
// Where a key's value came from, as errors name it: "--set key: key" for a key set on
// the command line (origins maps it to "--set key"), or inside one set whole ("--set
// lights: lights[0].type"), else "FILE: key".
std::string keyLocation(const std::string& file, const std::map<std::string, std::string>& origins,
                        const std::string& path);
// A number as error messages show it: shortest round-trip form.
std::string formatNumber(double v);

}  // namespace terra
