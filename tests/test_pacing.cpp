// The viewer's frame pacing (viewer/pacing.h) against a model view whose frames cost
// traceAllMs (scale / block)^2 to trace and imageMs scale^2 for the rest: it settles
// where a frame makes the target rate, keeps half resolution by sparser blocks as long
// as they pay for it, and one slow frame does not throw it.
#include <gtest/gtest.h>

#include "viewer/pacing.h"

using namespace terra;

namespace {

struct ModelView {
  double traceAllMs, imageMs;
  double traceMs(MovingResolution r) const {
    return traceAllMs * r.scale * r.scale / (r.block * r.block);
  }
  double frameMs(MovingResolution r) const { return traceMs(r) + imageMs * r.scale * r.scale; }
};

constexpr double kTargetFps = 20.0;
// What the pacer aims a frame at: 15% inside the target's 50 ms, so that the median
// frame makes it.
constexpr double kWantMs = 1000.0 / (kTargetFps * 1.15);

// Sixty frames from full resolution: where the pacer settles.
MovingResolution settle(FramePacer& pacer, const ModelView& view, bool reproject = true) {
  MovingResolution r{1.0, 2};
  for (int i = 0; i < 60; ++i) {
    const double frame = view.frameMs(reproject ? r : MovingResolution{r.scale, 1});
    r = pacer.update(kTargetFps, reproject, r, frame, reproject ? view.traceMs(r) : frame);
  }
  return r;
}

}  // namespace

TEST(FramePacer, ACheapViewKeepsFullResolutionIn2x2Blocks) {
  FramePacer pacer(2, 4);
  const MovingResolution r = settle(pacer, {80.0, 8.0});
  EXPECT_DOUBLE_EQ(r.scale, 1.0);
  EXPECT_EQ(r.block, 2);
}

TEST(FramePacer, ItSettlesWhereAFrameMakesTheTargetRate) {
  FramePacer pacer(2, 4);
  const ModelView view{200.0, 20.0};
  const MovingResolution r = settle(pacer, view);
  EXPECT_EQ(r.block, 2);
  EXPECT_LT(r.scale, 1.0);
  EXPECT_NEAR(view.frameMs(r), kWantMs, 0.5);
}

TEST(FramePacer, ACostlyViewKeepsHalfResolutionBySparserBlocks) {
  FramePacer pacer(2, 4);
  // Half resolution in 2x2 blocks would take 75 ms + 10 ms.
  const ModelView view{1200.0, 40.0};
  const MovingResolution r = settle(pacer, view);
  EXPECT_GT(r.block, 2);
  EXPECT_GE(r.scale, 0.5);
  EXPECT_LE(view.frameMs(r), kWantMs + 0.5);
}

TEST(FramePacer, BelowASixteenthTracedAtHalfResolutionTheResolutionFalls) {
  FramePacer pacer(2, 4);
  const ModelView view{8000.0, 40.0};
  const MovingResolution r = settle(pacer, view);
  EXPECT_EQ(r.block, 4);
  EXPECT_LT(r.scale, 0.5);
  EXPECT_GE(r.scale, FramePacer::kMinScale);
}

TEST(FramePacer, OneSlowFrameMovesTheTracedSideByAtMostThirtyPerCent) {
  FramePacer pacer(2, 4);
  const ModelView view{200.0, 20.0};
  MovingResolution r = settle(pacer, view);
  const double side = r.scale / r.block;
  // The driver's JIT: a frame ten times its cost.
  r = pacer.update(kTargetFps, true, r, 10.0 * view.frameMs(r), 10.0 * view.traceMs(r));
  EXPECT_GE(r.scale / r.block, 0.7 * side - 1e-12);
  // The median of three is not moved by one frame: the next frame is back.
  r = pacer.update(kTargetFps, true, r, view.frameMs(r), view.traceMs(r));
  r = pacer.update(kTargetFps, true, r, view.frameMs(r), view.traceMs(r));
  EXPECT_NEAR(r.scale / r.block, side, 0.02 * side);
}

TEST(FramePacer, WithoutReprojectionEveryPixelIsTracedAndOnlyTheResolutionMoves) {
  FramePacer pacer(2, 4);
  const ModelView view{300.0, 0.0};
  const MovingResolution r = settle(pacer, view, false);
  EXPECT_NEAR(300.0 * r.scale * r.scale, kWantMs, 0.5);
}
