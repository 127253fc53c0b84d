// terramarch-view: the first-person explorer (viewer/viewer.h). This file reads the
// command line and reports errors; the rest is the Viewer's.
#include <cstdio>
#include <string>

#include "core/error.h"
#include "viewer/viewer.h"

namespace {

int usage(std::FILE* out, int status) {
  std::fprintf(
      out,
      "usage: terramarch-view SCENE.json [--width W] [--height H] [--script FILE] [--frames N]\n"
      "                      [--screenshot OUT.png] [--stats OUT.json] [--walk] [--target-fps "
      "F]\n"
      "                      [--no-reproject]\n"
      "Explore a terramarch scene in first person: WASD and the mouse move, F1 hides the\n"
      "panel. --script runs a scripted walk (tests/scenes), --stats writes the frame times.\n"
      "Moving, each frame traces a quarter of the pixels and reprojects the rest from the\n"
      "frame before; --no-reproject traces them all (at a lower resolution to hold the rate).\n"
      "  --help, --version   this text, the version\n");
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace terra;
  ViewerOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(stdout, kExitOk);
    if (a == "--version") {
      std::printf("terramarch-view %s\n", TERRAMARCH_VERSION);
      return kExitOk;
    }
    if (a == "--no-reproject") {
      o.reproject = false;
      continue;
    }
    if (a == "--walk") {
      o.walk = true;
      continue;
    }
    if (!a.empty() && a[0] != '-') {
      o.scenePath = a;
      continue;
    }
    const bool takesValue = a == "--width" || a == "--height" || a == "--script" ||
                            a == "--frames" || a == "--screenshot" || a == "--stats" ||
                            a == "--target-fps";
    if (!takesValue) {
      std::fprintf(stderr, "terramarch-view: %s: unknown option\n", a.c_str());
      return kExitInput;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "terramarch-view: %s: option needs a value\n", a.c_str());
      return kExitInput;
    }
    const std::string v = argv[++i];
    try {
      if (a == "--width") o.width = std::stoi(v);
      if (a == "--height") o.height = std::stoi(v);
      if (a == "--frames") o.frames = std::stoi(v);
      if (a == "--target-fps") o.targetFps = std::stod(v);
    } catch (const std::exception&) {
      std::fprintf(stderr, "terramarch-view: %s %s: expected a number\n", a.c_str(), v.c_str());
      return kExitInput;
    }
    if (a == "--script") o.scriptPath = v;
    if (a == "--screenshot") o.screenshotPath = v;
    if (a == "--stats") o.statsPath = v;
  }
  if (o.scenePath.empty()) {
    std::fprintf(stderr, "terramarch-view: expected a scene file (terramarch-view --help)\n");
    return kExitInput;
  }
  if (o.width < 16 || o.height < 16) {
    std::fprintf(stderr,
                 "terramarch-view: --width %d --height %d: the window must be at least 16x16\n",
                 o.width, o.height);
    return kExitInput;
  }
  return exitStatusOf("terramarch-view", [&] {
    Viewer viewer(o);
    return viewer.run();
  });
}
