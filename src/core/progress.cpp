#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace terra {

bool stderrIsTerminal() {
  return isatty(STDERR_FILENO) == 1;
}

ProgressBar::ProgressBar(std::string label, int total, bool enabled)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      enabled_(enabled && stderrIsTerminal()) {
  draw();
}

ProgressBar::~ProgressBar() {
  if (enabled_ && !finished_) std::fputc('\n', stderr);
}

void ProgressBar::advance(int n) {
  done_ += n;
  draw();
}

void ProgressBar::finish() {
  if (finished_) return;
  done_ = total_;
  draw();
  if (enabled_) std::fputc('\n', stderr);
  finished_ = true;
}

void ProgressBar::draw() {
  if (!enabled_) return;
  constexpr int kWidth = 40;
  const int filled = done_ * kWidth / total_;
  std::fprintf(stderr, "\r%s [", label_.c_str());
  for (int i = 0; i < kWidth; ++i) std::fputc(i < filled ? '#' : '.', stderr);
  std::fprintf(stderr, "] %3d%%", done_ * 100 / total_);
  std::fflush(stderr);
}

}  // namespace terra
