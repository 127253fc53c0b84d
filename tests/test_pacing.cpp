// The viewer's frame pacing (viewer/pacing.h) against a model view whose frames cost
// traceAllMs (scale / block)^2 to trace and imageMs scale^2 for the rest: it settles
// where a frame makes the target rate, keeps half resolution by sparser blocks as long
// as they pay for it, and one slow frame does not throw it.
#include <gtest/gtest.h>

#include <cmath>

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

// A frame cut short (Reprojection::frame stopping at its budget) tells the pacer what the
// whole trace would have cost: tracing half the rows in 30 ms leads where tracing all of
// them in 60 ms would.
TEST(FramePacer, AFrameCutShortCountsAsTheWholeTraceItWouldHaveTaken) {
  FramePacer cut(2, 4), whole(2, 4);
  MovingResolution a{0.8, 2}, b{0.8, 2};
  for (int i = 0; i < 5; ++i) {
    a = cut.update(kTargetFps, true, a, 30.0 + 10.0, 30.0, 0.5);
    b = whole.update(kTargetFps, true, b, 60.0 + 10.0, 60.0);
    EXPECT_DOUBLE_EQ(a.scale, b.scale) << i;
    EXPECT_EQ(a.block, b.block) << i;
  }
}

// The trace's budget is the target period less what the rest of a frame costs at the
// next frame's resolution (it scales with the image) and a margin for the display; none
// before a frame has been measured.
TEST(FramePacer, TheTraceBudgetIsThePeriodLessTheRestOfTheFrame) {
  FramePacer pacer(2, 4);
  EXPECT_TRUE(std::isinf(pacer.traceBudgetMs(kTargetFps, {1.0, 2})));
  const ModelView view{400.0, 20.0};  // the rest: 20 ms at full resolution
  settle(pacer, view);
  for (const MovingResolution next : {MovingResolution{1.0, 2}, MovingResolution{0.5, 4}})
    EXPECT_NEAR(pacer.traceBudgetMs(kTargetFps, next),
                1000.0 / kTargetFps - 20.0 * next.scale * next.scale - FramePacer::kDisplayMarginMs,
                1e-9);
}

// One frame cut short does not take the resolution below half, however dear its bands
// were, where the same frame uncut would; a second in a row does.
TEST(FramePacer, OneFrameCutShortKeepsHalfResolutionASecondDoesNot) {
  FramePacer cut(2, 4), uncut(2, 4);
  const ModelView view{1200.0, 40.0};
  const MovingResolution r = settle(cut, view);
  settle(uncut, view);
  ASSERT_GE(r.scale, 0.5);
  // Then frames twice and four times as dear to trace (the second cut short at a quarter
  // of its rows, or traced whole).
  const double trace = view.traceMs(r), rest = view.frameMs(r) - trace;
  const MovingResolution a = cut.update(kTargetFps, true, r, 2 * trace + rest, 2 * trace);
  ASSERT_EQ(a.scale, uncut.update(kTargetFps, true, r, 2 * trace + rest, 2 * trace).scale);
  const MovingResolution whole = uncut.update(kTargetFps, true, a, 4 * trace + rest, 4 * trace);
  const MovingResolution first = cut.update(kTargetFps, true, a, trace + rest, trace, 0.25);
  EXPECT_LT(whole.scale, 0.5);
  EXPECT_DOUBLE_EQ(first.scale, 0.5);
  EXPECT_EQ(first.block, 4);
  const MovingResolution second = cut.update(kTargetFps, true, first, trace + rest, trace, 0.25);
  EXPECT_LT(second.scale, 0.5);
}
