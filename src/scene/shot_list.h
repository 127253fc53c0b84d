// Shot lists: many renders of one or more scenes, described in one file, split into
// equal shares for a cluster's array jobs (Slurm, Kubernetes Indexed Jobs, GNU parallel;
// docs/batch.md). No GL: the list is read, checked and planned before anything renders.
//
// The file (JSON, comments allowed):
//   {
//     "scene": "scenes/default.json",        // every shot's scene, unless the shot names one
//     "output": "out/{shot}.png",            // pattern: {shot}, {index}, {index:04d}, {frame:04d}
//     "set": ["render.width=640"],           // overrides for every shot
//     "shots": [
//       {"name": "north", "set": ["camera.position=[0,800,1500]"]},
//       {"name": "south", "scene": "scenes/hero.json"},
//       {"name": "fly", "frames": 120, "seconds": [0, 4]}   // along the scene's camera.path
//     ]
//   }
// Relative paths resolve against the shot list's folder. Each shot's stats go beside its
// image, with the extension .json; a shot whose image and stats both exist is complete
// (both are written atomically, the stats last), and a rerun skips it.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace terra {

struct Shot {
  int index = 0;           // position in the list, from 0
  int frame = 0;           // of an animated shot ("frames": its camera.time steps)
  std::string name;        // unique, [A-Za-z0-9._-]+
  std::string scenePath;   // resolved
  SceneOverrides sets;     // the list's, then the shot's
  std::string outputPath;  // the pattern filled in
  std::string statsPath;   // outputPath with the extension .json
};

struct ShotList {
  std::string file;
  std::vector<Shot> shots;
};

// Reads and checks a shot list. outputOverride, if not empty, replaces the file's
// "output" pattern (the command line's -o). Throws InputError naming the file and key:
// a missing or unknown key, a name used twice, a pattern that gives two shots one file.
ShotList loadShotList(const std::string& path, const std::string& outputOverride = "");

// "I/N": the I-th (from 0) of N shares. Throws InputError naming the value.
struct Shard {
  int index = 0, count = 1;
};
Shard parseShard(const std::string& text);

// The shots of shard s: the I-th of N nearly equal, contiguous runs of the list (so that
// the union over I is the list, in order, each shot once).
std::vector<Shot> shardShots(const ShotList& list, Shard s);

// Fills {shot}, {index} and {index:0Nd} (the place in the list), {frame} and
// {frame:0Nd} (the frame of an animated shot; the index where frame < 0) in pattern.
// Throws InputError naming the pattern for any other {...}.
std::string fillOutputPattern(const std::string& pattern, const std::string& shot, int index,
                              int frame = -1);

// Whether the shot's image and stats both exist: a complete shot.
bool shotIsComplete(const Shot& shot);

}  // namespace terra
