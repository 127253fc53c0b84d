// Scripted viewer sessions, for tests and CI: one event per line, "TIME COMMAND ARGS",
// '#' starts a comment, times in seconds of script time (a scripted run advances a
// fixed 1/30 s per frame, so that it is reproducible). The commands:
//   key NAME down|up     NAME: a letter or digit, SPACE or SHIFT
//   mouse DX DY          pixels of mouse motion
//   sky PATH             swap the sky (a folder of faces or an image)
//   heightmap PATH       swap the heightmap
//   mode walk|fly
//   screenshot PATH      the next frame, as a PNG
//   save PATH            the current shot, as a scene file
//   quit
// Paths given to sky and heightmap are relative to the script's folder; screenshot and
// save paths to the current directory. The parser checks every line, so a bad script
// fails before the window opens.
#pragma once

#include <string>
#include <vector>

namespace terra {

struct ScriptEvent {
  double time = 0.0;  // seconds of script time
  std::vector<std::string> words;
};

// Throws InputError naming "FILE:LINE" for a line that is not a known command.
std::vector<ScriptEvent> loadScript(const std::string& path);
// The same from text in memory; relative sky and heightmap paths resolve against baseDir.
std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& label,
                                     const std::string& baseDir);

// What a script can do to the viewer; the interpreter calls one of these per event.
class ScriptTarget {
 public:
  virtual ~ScriptTarget() = default;
  virtual void scriptKey(int glfwKey, bool down) = 0;
  virtual void scriptMouse(double dx, double dy) = 0;
  virtual void scriptSky(const std::string& path) = 0;
  virtual void scriptHeightmap(const std::string& path) = 0;
  virtual void scriptWalk(bool walk) = 0;
  virtual void scriptScreenshot(const std::string& path) = 0;
  virtual void scriptSave(const std::string& path) = 0;
};

// Plays the events due by timeSeconds, from next on; returns false once a quit is
// played (the rest are not).
bool playScript(const std::vector<ScriptEvent>& events, size_t& next, double timeSeconds,
                ScriptTarget& target);

}  // namespace terra
