#include "viewer/pacing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terra {

namespace {

double median3(std::array<double, 3> v) {
  std::sort(v.begin(), v.end());
  return v[1];
}

}  // namespace

MovingResolution FramePacer::update(double targetFps, bool reproject, MovingResolution used,
                                    double frameMs, double traceMs, double tracedFraction) {
  // Aim 15% above the target so that the median frame, not just the mean, makes it.
  const double wantMs = 1000.0 / (targetFps * 1.15);
  const int usedBlock = reproject ? used.block : 1;
  const double usedSide = used.scale / usedBlock;  // the square root of the fraction traced
  const double traceAll =
      std::max(traceMs, 0.5) / (usedSide * usedSide * std::clamp(tracedFraction, 0.01, 1.0));
  const double image =
      reproject ? std::max(frameMs - traceMs, 0.0) / (used.scale * used.scale) : 0.0;
  const int slot = frames_++ % 3;
  traceAllMs_[slot] = traceAll;
  imageMs_[slot] = image;
  const double traceAllMs = recent(traceAllMs_), imageMs = recent(imageMs_);

  // The resolution at which a frame in blocks of side b takes wantMs.
  auto scaleFor = [&](int b) { return std::sqrt(wantMs / (traceAllMs / (b * b) + imageMs)); };
  MovingResolution next;
  if (!reproject) {
    next = {scaleFor(1), minBlock_};
  } else {
    next.block = minBlock_;
    while (next.block < maxBlock_ && scaleFor(next.block) < 0.5) ++next.block;
    next.scale = scaleFor(next.block);
  }
  // The traced side moves by at most 30% a frame: one slow frame (a load, the driver's
  // JIT) must not send it to the floor, from where it takes a second to climb back.
  // Held back so, it keeps half resolution by a sparser block where one can (a step
  // from 4x4 blocks to 3x3 that the limit slows would otherwise dip below half).
  const double side =
      std::clamp(next.scale / (reproject ? next.block : 1), 0.7 * usedSide, 1.3 * usedSide);
  if (reproject)
    next.block = std::max(next.block, std::min(maxBlock_, int(std::ceil(0.5 / side - 1e-9))));
  next.scale = std::clamp(side * (reproject ? next.block : 1), kMinScale, 1.0);
  // A frame cut short has kept its time already, by the history: on its own it does not
  // take the resolution below half (its whole trace is extrapolated from the bands it
  // traced, which may hold all of what is dear). A second in a row does.
  cutStreak_ = tracedFraction < 1.0 ? cutStreak_ + 1 : 0;
  if (reproject && cutStreak_ == 1 && next.scale < 0.5 && used.scale >= 0.5)
    next = {0.5, maxBlock_};
  return next;
}

double FramePacer::recent(const std::array<double, 3>& ring) const {
  return frames_ < 3 ? ring[(frames_ - 1) % 3] : median3(ring);
}

double FramePacer::traceBudgetMs(double targetFps, MovingResolution next) const {
  if (frames_ == 0) return std::numeric_limits<double>::infinity();
  return 1000.0 / targetFps - recent(imageMs_) * next.scale * next.scale - kDisplayMarginMs;
}

}  // namespace terra
