#include "scene/json_reader.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace terra {

using nlohmann::json;

std::string jsonTypeName(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "number";
    case json::value_t::string:
      return "string";
    case json::value_t::array:
      return "array";
    case json::value_t::object:
      return "object";
    default:
      return "value";
  }
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

JsonReader::JsonReader(const json& root, std::string file,
                       std::map<std::string, std::string> origins)
    : root_(root), file_(std::move(file)), origins_(std::move(origins)) {
  if (!root_.is_object())
    throw InputError(file_, "expected a JSON object at top level, got " + jsonTypeName(root_));
}

namespace {

// "objects[3].radius" -> "objects[].radius": the form known keys are recorded in.
std::string normalisePath(const std::string& path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

}  // namespace

const json* JsonReader::find(const std::string& path) const {
  const json* node = &root_;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    long index = -1;
    if (size_t br = key.find('['); br != std::string::npos) {
      index = std::stol(key.substr(br + 1));
      key = key.substr(0, br);
    }
    if (!node->is_object()) return nullptr;
    auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
    if (index >= 0) {
      if (!node->is_array() || size_t(index) >= node->size()) return nullptr;
      node = &(*node)[size_t(index)];
    }
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

size_t JsonReader::objectArray(const std::string& path, size_t maxCount, const std::string& noun) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return 0;
  if (!v->is_array()) fail(path, "expected array of objects, got " + jsonTypeName(*v));
  if (v->size() > maxCount)
    fail(path,
         "at most " + std::to_string(maxCount) + " " + noun + ", got " + std::to_string(v->size()));
  for (size_t i = 0; i < v->size(); ++i)
    if (!(*v)[i].is_object())
      fail(path + "[" + std::to_string(i) + "]", "expected object, got " + jsonTypeName((*v)[i]));
  return v->size();
}

bool JsonReader::has(const std::string& path) const {
  return find(path) != nullptr;
}

bool JsonReader::fromCommandLine(const std::string& path) const {
  return origins_.count(path) != 0;
}

std::string keyLocation(const std::string& file, const std::map<std::string, std::string>& origins,
                        const std::string& path) {
  // The key itself, or the nearest enclosing one, was set: "--set lights=[...]" owns
  // lights[0].type.
  for (std::string key = path;;) {
    auto it = origins.find(key);
    if (it != origins.end()) return it->second + ": " + path;
    const size_t cut = key.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) break;
    key.resize(cut);
  }
  return file + ": " + path;
}

std::string JsonReader::location(const std::string& path) const {
  return keyLocation(file_, origins_, path);
}

void JsonReader::fail(const std::string& path, const std::string& what) const {
  throw InputError(location(path), what);
}

void JsonReader::section(const std::string& path) {
  known_.insert(normalisePath(path));
  if (const json* v = find(path); v && !v->is_object())
    fail(path, "expected object, got " + jsonTypeName(*v));
}

double JsonReader::number(const std::string& path, double def, double lo, double hi) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return def;
  if (!v->is_number()) fail(path, "expected number, got " + jsonTypeName(*v));
  double d = v->get<double>();
  if (!std::isfinite(d)) fail(path, "expected a finite number");
  if (d < lo || d > hi)
    fail(path, "value " + formatNumber(d) + " is out of range [" + formatNumber(lo) + ", " +
                   formatNumber(hi) + "]");
  return d;
}

int JsonReader::integer(const std::string& path, int def, int lo, int hi) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return def;
  if (!v->is_number()) fail(path, "expected integer, got " + jsonTypeName(*v));
  double d = v->get<double>();
  if (d != std::floor(d)) fail(path, "expected integer, got " + formatNumber(d));
  if (d < lo || d > hi)
    fail(path, "value " + formatNumber(d) + " is out of range [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  return int(d);
}

bool JsonReader::boolean(const std::string& path, bool def) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return def;
  if (!v->is_boolean()) fail(path, "expected boolean, got " + jsonTypeName(*v));
  return v->get<bool>();
}

std::string JsonReader::string(const std::string& path, const std::string& def) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return def;
  if (!v->is_string()) fail(path, "expected string, got " + jsonTypeName(*v));
  return v->get<std::string>();
}

std::optional<std::string> JsonReader::stringIfString(const std::string& path) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (v && v->is_string()) return v->get<std::string>();
  return std::nullopt;
}

std::vector<std::string> JsonReader::strings(const std::string& path, size_t n) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  if (!v) return {};
  if (!v->is_array() || (n != kAnyLength && v->size() != n))
    fail(path, (n == kAnyLength ? std::string("expected array of strings")
                                : "expected array of " + std::to_string(n) + " strings") +
                   ", got " +
                   (v->is_array() ? std::to_string(v->size()) + " elements" : jsonTypeName(*v)));
  std::vector<std::string> out;
  for (size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string())
      fail(path,
           "element " + std::to_string(i) + ": expected string, got " + jsonTypeName((*v)[i]));
    out.push_back((*v)[i].get<std::string>());
  }
  return out;
}

std::string JsonReader::choice(const std::string& path, const std::string& def,
                               const std::vector<std::string>& allowed) {
  std::string s = string(path, def);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(path, "unknown value '" + s + "', expected one of: " + list);
}

template <int N>
static glm::vec<N, double> readVector(JsonReader& r, const json* v, const std::string& path,
                                      double lo, double hi) {
  glm::vec<N, double> out{};
  if (!v->is_array())
    r.fail(path, "expected array of " + std::to_string(N) + " numbers, got " + jsonTypeName(*v));
  if (v->size() != size_t(N))
    r.fail(path,
           "expected array of " + std::to_string(N) + " numbers, got " + std::to_string(v->size()));
  for (int i = 0; i < N; ++i) {
    const json& e = (*v)[size_t(i)];
    if (!e.is_number())
      r.fail(path, "element " + std::to_string(i) + ": expected number, got " + jsonTypeName(e));
    out[i] = e.get<double>();
    if (!std::isfinite(out[i]))
      r.fail(path, "element " + std::to_string(i) + ": expected a finite number");
    if (!(out[i] >= lo && out[i] <= hi))
      r.fail(path, "element " + std::to_string(i) + ": value " + formatNumber(out[i]) +
                       " is out of range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  }
  return out;
}

glm::dvec2 JsonReader::vec2(const std::string& path, glm::dvec2 def, double lo, double hi) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  return v ? readVector<2>(*this, v, path, lo, hi) : def;
}

glm::dvec3 JsonReader::vec3(const std::string& path, glm::dvec3 def, double lo, double hi) {
  known_.insert(normalisePath(path));
  const json* v = find(path);
  return v ? readVector<3>(*this, v, path, lo, hi) : def;
}

void JsonReader::checkUnknown(const json& node, const std::string& prefix) const {
  for (auto it = node.begin(); it != node.end(); ++it) {
    std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (!known_.count(normalisePath(path))) {
      // Leading-underscore keys are comments by convention ("_note": "...").
      if (!it.key().empty() && it.key()[0] == '_') continue;
      fail(path, "unknown key");
    }
    if (it->is_object()) checkUnknown(*it, path);
    if (it->is_array())
      for (size_t i = 0; i < it->size(); ++i)
        if ((*it)[i].is_object()) checkUnknown((*it)[i], path + "[" + std::to_string(i) + "]");
  }
}

void JsonReader::finish() const {
  checkUnknown(root_, "");
}

}  // namespace terra
