// The viewer's moving frames held at the target frame rate: the resolution and the
// reprojection's block for the next frame, from what the last few cost. Tracing follows
// the pixels traced, the window's times (scale / block)^2; the resolve and the display
// follow the image's, the window's times scale^2 (render/reprojection.h).
//
// Reprojecting, the resolution falls to half the window's at most while sparser blocks
// can pay for the rest: the reprojected history keeps what stays in view sharp, where a
// lower resolution blurs all of it (tests/test_reprojection.cpp measures it). Only
// below a sixteenth traced at half resolution does the resolution fall further.
#pragma once

#include <array>

namespace terra {

struct MovingResolution {
  double scale = 1.0;  // the image's resolution over the window's
  int block = 2;       // the reprojection's block side (unused without reprojection)
};

class FramePacer {
 public:
  // The block sides the reprojection takes (Reprojection::kMinBlock, kMaxBlock).
  FramePacer(int minBlock, int maxBlock) : minBlock_(minBlock), maxBlock_(maxBlock) {}

  // One moving frame's cost at the resolution it used: frameMs in all, traceMs of it
  // spent tracing (the whole frame without reprojection), which traced tracedFraction of
  // its rows (less than 1 where it ran out of budget). Returns the next frame's, to hold
  // targetFps frames a second. reproject: whether moving frames reproject (otherwise each
  // traces every pixel of its image).
  MovingResolution update(double targetFps, bool reproject, MovingResolution used, double frameMs,
                          double traceMs, double tracedFraction = 1.0);
  // What the trace of a frame at `next` may take so that the whole frame ends within a
  // period of targetFps: the period less the rest of the frame, as the last frames
  // measured it, and kDisplayMarginMs. Infinite before any frame has been measured.
  double traceBudgetMs(double targetFps, MovingResolution next) const;
  static constexpr double kDisplayMarginMs = 3.0;

  static constexpr double kMinScale = 0.15;

 private:
  int minBlock_, maxBlock_;
  // The last three frames' costs scaled to the whole window: of tracing every pixel,
  // and of the rest of a frame at full resolution, ms (rings; medians are used, so that
  // the rate does not chase every frame's noise).
  std::array<double, 3> traceAllMs_{}, imageMs_{};
  int frames_ = 0;
  int cutStreak_ = 0;  // frames cut short in a row, to the last
  // A ring's estimate: its median, or the last frame's before there are three (frames_ > 0).
  double recent(const std::array<double, 3>& ring) const;
};

}  // namespace terra
