#include "scene/shot_list.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "scene/json_reader.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

std::string resolve(const std::string& base, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base) / p).lexically_normal().string();
}

// "set": an array of "key=value" strings, each an override with its origin named.
SceneOverrides readSets(JsonReader& r, const std::string& key) {
  SceneOverrides sets;
  const std::vector<std::string> texts = r.strings(key, JsonReader::kAnyLength);
  for (size_t i = 0; i < texts.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (texts[i].find('=') == std::string::npos)
      r.fail(k, "expected key=value, got '" + shortenForMessage(texts[i]) + "'");
    sets.push_back(SceneOverride(texts[i], r.file() + ": " + k));
  }
  return sets;
}

bool validName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return false;
  return true;
}

}  // namespace

std::string fillOutputPattern(const std::string& pattern, const std::string& shot, int index,
                              int frame) {
  if (frame < 0) frame = index;
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const size_t close = pattern.find('}', i);
    if (close == std::string::npos)
      throw InputError(shortenForMessage(pattern), "output pattern: unclosed '{'");
    const std::string field = pattern.substr(i + 1, close - i - 1);
    if (field == "shot") {
      out += shot;
    } else if (field == "index" || field == "frame") {
      out += std::to_string(field == "index" ? index : frame);
    } else if ((field.rfind("index:0", 0) == 0 || field.rfind("frame:0", 0) == 0) &&
               field.size() == 9 && std::isdigit(static_cast<unsigned char>(field[7])) &&
               field[8] == 'd') {
      const size_t width = size_t(field[7] - '0');
      std::string n = std::to_string(field[0] == 'i' ? index : frame);
      out += std::string(n.size() < width ? width - n.size() : 0, '0') + n;
    } else {
      throw InputError(shortenForMessage(pattern),
                       "output pattern: unknown field {" + shortenForMessage(field, 40) +
                           "}; expected {shot}, {index}, {index:04d} or {frame:04d}");
    }
    i = close;
  }
  return out;
}

ShotList loadShotList(const std::string& path, const std::string& outputOverride) {
  checkInputFile(path, "shot list", kMaxSceneFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open shot list");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = parseJsonObject(text.str(), path);
  JsonReader r(doc, path);
  std::string base = fs::path(path).parent_path().string();
  if (base.empty()) base = ".";

  ShotList list;
  list.file = path;
  const std::string scene = r.string("scene", "");
  const std::string filePattern = resolve(base, r.string("output", ""));
  const std::string pattern = outputOverride.empty() ? filePattern : outputOverride;
  if (outputOverride.empty() && pattern.empty())
    r.fail("output", "missing: the image path pattern, e.g. \"out/{shot}.png\"");
  const SceneOverrides common = readSets(r, "set");
  const size_t n = r.objectArray("shots");
  if (n == 0) r.fail("shots", "missing or empty: the list of shots");
  std::map<std::string, int> names, outputs;
  for (size_t i = 0; i < n; ++i) {
    const std::string k = "shots[" + std::to_string(i) + "]";
    Shot s;
    s.index = int(i);
    s.name = r.string(k + ".name", "");
    if (!validName(s.name))
      r.fail(k + ".name", s.name.empty() ? "every shot needs a name"
                                         : "'" + shortenForMessage(s.name, 60) +
                                               "': use letters, digits, '.', '_' and '-' only");
    if (auto [it, fresh] = names.emplace(s.name, int(i)); !fresh)
      r.fail(k + ".name",
             "'" + s.name + "' is also shots[" + std::to_string(it->second) + "]'s name");
    const std::string own = r.string(k + ".scene", "");
    s.scenePath = resolve(base, own.empty() ? scene : own);
    if (s.scenePath.empty())
      r.fail(k + ".scene", "no scene: give \"scene\" for the list or for the shot");
    s.sets = common;
    for (auto& o : readSets(r, k + ".set")) s.sets.push_back(o);
    // An animated shot: frames evenly over [t0, t1] seconds of the scene's camera path,
    // each its own entry of the list, so that shards split a long shot too.
    const int frames = r.integer(k + ".frames", 1, 1, 1000000);
    const glm::dvec2 seconds = r.vec2(k + ".seconds", {0.0, 0.0}, -1e9, 1e9);
    if (frames > 1 && !r.has(k + ".seconds"))
      r.fail(k + ".frames", "an animated shot needs \"seconds\": [t0, t1] along the camera path");
    for (int f = 0; f < frames; ++f) {
      Shot frame = s;
      frame.index = int(list.shots.size());
      frame.frame = f;
      if (frames > 1)
        frame.sets.push_back(SceneOverride(
            "camera.time=" + formatNumber(seconds.x + (seconds.y - seconds.x) * f / (frames - 1)),
            path + ": " + k + ".frames"));
      frame.outputPath = fillOutputPattern(pattern, frame.name, frame.index, frame.frame);
      const std::string ext = fs::path(frame.outputPath).extension().string();
      if (ext != ".png" && ext != ".exr")
        throw InputError(
            path, "output: '" + shortenForMessage(frame.outputPath) + "' must end in .png or .exr");
      frame.statsPath = fs::path(frame.outputPath).replace_extension(".json").string();
      if (auto [it, fresh] = outputs.emplace(frame.outputPath, frame.index); !fresh)
        throw InputError(path, "output: the pattern gives shots " + std::to_string(it->second) +
                                   " and " + std::to_string(frame.index) + " the same file " +
                                   shortenForMessage(frame.outputPath) +
                                   " (use {shot}, {index} or {frame:04d})");
      list.shots.push_back(std::move(frame));
    }
  }
  r.finish();
  return list;
}

Shard parseShard(const std::string& text) {
  Shard s;
  const size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("trailing");
    const std::string count = text.substr(slash + 1);
    s.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument("trailing");
  } catch (const std::logic_error&) {
    throw InputError("--shard " + shortenForMessage(text, 60), "expected I/N, e.g. 0/4");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw InputError("--shard " + text, "expected 0 <= I < N");
  return s;
}

std::vector<Shot> shardShots(const ShotList& list, Shard s) {
  const size_t total = list.shots.size();
  const size_t first = total * size_t(s.index) / size_t(s.count);
  const size_t last = total * size_t(s.index + 1) / size_t(s.count);
  return {list.shots.begin() + std::ptrdiff_t(first), list.shots.begin() + std::ptrdiff_t(last)};
}

bool shotIsComplete(const Shot& shot) {
  std::error_code ec;
  return fs::is_regular_file(shot.outputPath, ec) && fs::is_regular_file(shot.statsPath, ec);
}

}  // namespace terra
