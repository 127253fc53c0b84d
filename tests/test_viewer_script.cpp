// The viewer's script format and interpreter, without a window: every line is checked
// at load (so a bad script fails before the window opens), and the events play in time
// order through the ScriptTarget interface.
#include <gtest/gtest.h>

#include "core/error.h"
#include "viewer/script.h"

using namespace terra;

namespace {

struct Recorder : ScriptTarget {
  std::vector<std::string> calls;
  void scriptKey(int key, bool down) override {
    calls.push_back("key " + std::to_string(key) + (down ? " down" : " up"));
  }
  void scriptMouse(double dx, double dy) override {
    calls.push_back("mouse " + std::to_string(int(dx)) + " " + std::to_string(int(dy)));
  }
  void scriptSky(const std::string& p) override { calls.push_back("sky " + p); }
  void scriptHeightmap(const std::string& p) override { calls.push_back("heightmap " + p); }
  void scriptWalk(bool walk) override { calls.push_back(walk ? "walk" : "fly"); }
  void scriptScreenshot(const std::string& p) override { calls.push_back("screenshot " + p); }
  void scriptSave(const std::string& p) override { calls.push_back("save " + p); }
};

std::string errorOf(const std::string& text) {
  try {
    parseScript(text, "s.txt", "base");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ViewerScript, PlaysEventsInTimeOrderUpToTheClock) {
  const auto events = parseScript(
      "# a comment\n"
      "1.0 key W up\n"
      "0.0 mode walk   # trailing comment\n"
      "0.0 key w down\n"
      "0.5 mouse 10 -4\n"
      "1.5 sky skies/a\n"
      "1.5 heightmap /abs/h.png\n"
      "2.0 screenshot x.png\n"
      "2.0 save x.json\n"
      "3.0 quit\n"
      "4.0 mode fly\n",
      "s.txt", "base");
  Recorder r;
  size_t next = 0;
  EXPECT_TRUE(playScript(events, next, 0.75, r));
  EXPECT_EQ(r.calls, (std::vector<std::string>{"walk", "key 87 down", "mouse 10 -4"}));
  EXPECT_TRUE(playScript(events, next, 2.0, r));
  EXPECT_EQ(r.calls.size(), 8u);
  EXPECT_EQ(r.calls[3], "key 87 up");
  EXPECT_EQ(r.calls[4], "sky base/skies/a") << "relative to the script's folder";
  EXPECT_EQ(r.calls[5], "heightmap /abs/h.png");
  EXPECT_EQ(r.calls[6], "screenshot x.png") << "relative to the current directory";
  EXPECT_FALSE(playScript(events, next, 10.0, r)) << "quit ends the script";
  EXPECT_EQ(r.calls.size(), 8u) << "nothing plays after quit";
}

TEST(ViewerScript, EveryBadLineIsNamedByFileAndLine) {
  EXPECT_EQ(errorOf("0.5\n"), "s.txt:1: expected a command after the time");
  EXPECT_EQ(errorOf("\nsoon key W down\n"), "s.txt:2: expected a time in seconds, got 'soon'");
  EXPECT_EQ(errorOf("0 jump\n"), "s.txt:1: unknown command 'jump'");
  EXPECT_EQ(errorOf("0 key W\n"), "s.txt:1: 'key' takes 2 argument(s), got 1");
  EXPECT_EQ(errorOf("0 key F1 down\n"),
            "s.txt:1: expected 'key NAME down|up' with NAME a letter, digit, SPACE or SHIFT");
  EXPECT_EQ(errorOf("0 mouse left 3\n"), "s.txt:1: expected 'mouse DX DY' in pixels");
  EXPECT_EQ(errorOf("0 mode swim\n"), "s.txt:1: expected 'mode walk' or 'mode fly'");
  EXPECT_EQ(errorOf("0 quit now\n"), "s.txt:1: 'quit' takes 0 argument(s), got 1");
  EXPECT_THROW(loadScript("/no/such/script.txt"), InputError);
}
