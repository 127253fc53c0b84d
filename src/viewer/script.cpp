#include "viewer/script.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"

namespace fs = std::filesystem;

namespace terra {

namespace {

// The number of arguments each command takes.
const std::map<std::string, size_t> kArity = {
    {"key", 2},  {"mouse", 2},      {"sky", 1},  {"heightmap", 1},
    {"mode", 1}, {"screenshot", 1}, {"save", 1}, {"quit", 0},
};

int keyCode(const std::string& name) {
  if (name == "SPACE") return GLFW_KEY_SPACE;
  if (name == "SHIFT") return GLFW_KEY_LEFT_SHIFT;
  if (name.size() == 1 && std::isalnum(static_cast<unsigned char>(name[0])))
    return std::toupper(static_cast<unsigned char>(name[0]));  // GLFW's letter and digit keys
  return -1;
}

bool isNumber(const std::string& s) {
  std::istringstream in(s);
  double v;
  return (in >> v) && in.eof();
}

}  // namespace

std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& label,
                                     const std::string& baseDir) {
  std::vector<ScriptEvent> events;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string where = label + ":" + std::to_string(lineNo);
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ss(line);
    ScriptEvent e;
    std::string first;
    if (!(ss >> first)) continue;  // blank or comment
    if (!isNumber(first))
      throw InputError(where, "expected a time in seconds, got '" + first + "'");
    e.time = std::stod(first);
    for (std::string w; ss >> w;) e.words.push_back(w);
    if (e.words.empty()) throw InputError(where, "expected a command after the time");
    const std::string& cmd = e.words[0];
    auto arity = kArity.find(cmd);
    if (arity == kArity.end()) throw InputError(where, "unknown command '" + cmd + "'");
    if (e.words.size() != arity->second + 1)
      throw InputError(where, "'" + cmd + "' takes " + std::to_string(arity->second) +
                                  " argument(s), got " + std::to_string(e.words.size() - 1));
    if (cmd == "key" && (keyCode(e.words[1]) < 0 || (e.words[2] != "down" && e.words[2] != "up")))
      throw InputError(where,
                       "expected 'key NAME down|up' with NAME a letter, digit, SPACE or SHIFT");
    if (cmd == "mouse" && !(isNumber(e.words[1]) && isNumber(e.words[2])))
      throw InputError(where, "expected 'mouse DX DY' in pixels");
    if (cmd == "mode" && e.words[1] != "walk" && e.words[1] != "fly")
      throw InputError(where, "expected 'mode walk' or 'mode fly'");
    if ((cmd == "sky" || cmd == "heightmap") && fs::path(e.words[1]).is_relative())
      e.words[1] = (fs::path(baseDir) / e.words[1]).lexically_normal().string();
    events.push_back(e);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) { return a.time < b.time; });
  return events;
}

std::vector<ScriptEvent> loadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open script");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScript(ss.str(), path, fs::path(path).parent_path().string());
}

bool playScript(const std::vector<ScriptEvent>& events, size_t& next, double timeSeconds,
                ScriptTarget& target) {
  while (next < events.size() && events[next].time <= timeSeconds) {
    const std::vector<std::string>& w = events[next++].words;
    const std::string& cmd = w[0];
    if (cmd == "key")
      target.scriptKey(keyCode(w[1]), w[2] == "down");
    else if (cmd == "mouse")
      target.scriptMouse(std::stod(w[1]), std::stod(w[2]));
    else if (cmd == "sky")
      target.scriptSky(w[1]);
    else if (cmd == "heightmap")
      target.scriptHeightmap(w[1]);
    else if (cmd == "mode")
      target.scriptWalk(w[1] == "walk");
    else if (cmd == "screenshot")
      target.scriptScreenshot(w[1]);
    else if (cmd == "save")
      target.scriptSave(w[1]);
    else if (cmd == "quit")
      return false;
  }
  return true;
}

}  // namespace terra
