// A progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
#pragma once

#include <string>

namespace terra {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total, bool enabled);
  ~ProgressBar();
  void advance(int n = 1);
  void finish();

 private:
  void draw();
  std::string label_;
  int total_;
  int done_ = 0;
  bool enabled_;
  bool finished_ = false;
};

bool stderrIsTerminal();

}  // namespace terra
