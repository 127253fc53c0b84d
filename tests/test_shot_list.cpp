// Shot lists (src/scene/shot_list.h): output patterns, shards that partition the list,
// and the errors a list can carry, each naming the file and key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "scene/json_reader.h"
#include "scene/shot_list.h"
#include "test_util.h"

using namespace terra;

namespace {

std::string errorOf(const std::string& path) {
  try {
    loadShotList(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ShotList, PatternsFillNamesAndPaddedIndices) {
  EXPECT_EQ(fillOutputPattern("out/{shot}.png", "north", 3), "out/north.png");
  EXPECT_EQ(fillOutputPattern("f{frame:04d}.exr", "a", 7), "f0007.exr");
  EXPECT_EQ(fillOutputPattern("{index:03d}_{shot}_{index}.png", "b", 12), "012_b_12.png");
  EXPECT_EQ(fillOutputPattern("{index:02d}.png", "c", 1234), "1234.png");
  EXPECT_THROW(fillOutputPattern("{camera}.png", "a", 0), InputError);
  EXPECT_THROW(fillOutputPattern("{shot.png", "a", 0), InputError);
}

TEST(ShotList, ShardsPartitionTheListInOrder) {
  ShotList list;
  for (int total = 0; total <= 11; ++total) {
    list.shots.clear();
    for (int i = 0; i < total; ++i) list.shots.push_back(Shot{i, 0, "s" + std::to_string(i)});
    for (int n = 1; n <= 7; ++n) {
      std::vector<int> seen;
      size_t smallest = 1000, largest = 0;
      for (int i = 0; i < n; ++i) {
        const std::vector<Shot> part = shardShots(list, Shard{i, n});
        smallest = std::min(smallest, part.size());
        largest = std::max(largest, part.size());
        for (const Shot& s : part) seen.push_back(s.index);
      }
      ASSERT_EQ(int(seen.size()), total) << total << " shots in " << n;
      for (int i = 0; i < total; ++i) EXPECT_EQ(seen[size_t(i)], i);
      EXPECT_LE(largest - smallest, 1u) << "shares of " << total << " in " << n << " are not equal";
    }
  }
  EXPECT_EQ(parseShard("3/8").index, 3);
  EXPECT_EQ(parseShard("3/8").count, 8);
  for (const char* bad : {"8/8", "-1/4", "1", "1/0", "a/b", "1/4x", ""})
    EXPECT_THROW(parseShard(bad), InputError) << bad;
}

TEST(ShotList, ReadsScenesSetsAndOutputsRelativeToTheList) {
  test::TempDir dir;
  const std::string path = dir.file("shots.json");
  std::ofstream(path) << R"({
    // comments are allowed
    "scene": "scenes/a.json",
    "output": "out/{shot}.png",
    "set": ["render.width=64"],
    "shots": [{"name": "one", "set": ["camera.yaw=90"]},
              {"name": "two", "scene": "/abs/b.json"}]})";
  const ShotList list = loadShotList(path);
  ASSERT_EQ(list.shots.size(), 2u);
  EXPECT_EQ(list.shots[0].scenePath, dir.file("scenes/a.json"));
  EXPECT_EQ(list.shots[1].scenePath, "/abs/b.json");
  EXPECT_EQ(list.shots[0].outputPath, dir.file("out/one.png"));
  EXPECT_EQ(list.shots[0].statsPath, dir.file("out/one.json"));
  ASSERT_EQ(list.shots[0].sets.size(), 2u);
  EXPECT_EQ(list.shots[0].sets[1].assignment, "camera.yaw=90");
  EXPECT_EQ(list.shots[1].sets.size(), 1u);
  EXPECT_EQ(loadShotList(path, "x/{index:02d}.exr").shots[1].outputPath, "x/01.exr");
}

TEST(ShotList, ErrorsNameTheFileAndKey) {
  test::TempDir dir;
  struct Case {
    const char* text;
    const char* needle;
  };
  const Case cases[] = {
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": []})", "shots: missing or empty"},
      {R"({"scene": "a.json", "shots": [{"name": "a"}]})", "output: missing"},
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": [{"name": "a"}, {"name": "a"}]})",
       "shots[1].name: 'a' is also shots[0]'s name"},
      {R"({"scene": "a.json", "output": "same.png", "shots": [{"name": "a"}, {"name": "b"}]})",
       "the pattern gives shots 0 and 1 the same file"},
      {R"({"scene": "a.json", "output": "{shot}.jpg", "shots": [{"name": "a"}]})",
       "must end in .png or .exr"},
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": [{"name": "a b"}]})",
       "shots[0].name: 'a b'"},
      {R"({"output": "{shot}.png", "shots": [{"name": "a"}]})", "shots[0].scene: no scene"},
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": [{"name": "a", "set": ["width"]}]})",
       "shots[0].set[0]: expected key=value"},
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": [{"name": "a", "camera": 1}]})",
       "shots[0].camera: unknown key"},
      {R"({"scene": "a.json", "output": "{shot}.png", "set": "render.spp=2", "shots": [{"name": "a"}]})",
       "set: expected array of strings"},
      {R"({"scene": "a.json", "output": "{shot}.png", "shots": [{"name": "a"}]}x)",
       "malformed JSON"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = dir.file("bad" + std::to_string(i++) + ".json");
    std::ofstream(path) << c.text;
    const std::string message = errorOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(c.needle), std::string::npos) << c.text << "\n -> " << message;
  }
  EXPECT_NE(errorOf(dir.file("none.json")).find("none.json"), std::string::npos);
}

// An animated shot becomes one entry per frame, each at its camera.time, numbered by
// {frame} within the shot and by {index} in the list.
TEST(ShotList, AnAnimatedShotIsOneEntryPerFrame) {
  test::TempDir dir;
  const std::string path = dir.file("fly.json");
  std::ofstream(path) << R"({"scene": "a.json", "output": "{shot}_{frame:03d}.png",
    "shots": [{"name": "still"}, {"name": "fly", "frames": 5, "seconds": [1, 3]}]})";
  const ShotList list = loadShotList(path);
  ASSERT_EQ(list.shots.size(), 6u);
  EXPECT_EQ(list.shots[0].outputPath, dir.file("still_000.png"));
  for (int f = 0; f < 5; ++f) {
    const Shot& s = list.shots[size_t(1 + f)];
    EXPECT_EQ(s.index, 1 + f);
    EXPECT_EQ(s.frame, f);
    char name[32];
    std::snprintf(name, sizeof name, "fly_%03d.png", f);
    EXPECT_EQ(s.outputPath, dir.file(name));
    ASSERT_FALSE(s.sets.empty());
    EXPECT_EQ(s.sets.back().assignment, "camera.time=" + formatNumber(1.0 + 0.5 * f));
  }
  std::ofstream(dir.file("bad.json")) << R"({"scene": "a.json", "output": "{shot}.png",
    "shots": [{"name": "fly", "frames": 3}]})";
  EXPECT_NE(errorOf(dir.file("bad.json")).find("shots[0].frames: an animated shot needs"),
            std::string::npos);
  std::ofstream(dir.file("same.json")) << R"({"scene": "a.json", "output": "{shot}.png",
    "shots": [{"name": "fly", "frames": 3, "seconds": [0, 1]}]})";
  EXPECT_NE(errorOf(dir.file("same.json")).find("the same file"), std::string::npos);
}
