#include "viewer/pacing.h"

#include <algorithm>
#include <cmath>

namespace terra {

namespace {

double median3(std::array<double, 3> v) {
  std::sort(v.begin(), v.end());
  return v[1];
}

}  // namespace

MovingResolution FramePacer::update(double targetFps, bool reproject, MovingResolution used,
                                    double frameMs, double traceMs) {
  // Aim 15% above the target so that the median frame, not just the mean, makes it.
  const double wantMs = 1000.0 / (targetFps * 1.15);
  const int usedBlock = reproject ? used.block : 1;
  const double usedSide = used.scale / usedBlock;  // the square root of the fraction traced
  const double traceAll = std::max(traceMs, 0.5) / (usedSide * usedSide);
  const double image =
      reproject ? std::max(frameMs - traceMs, 0.0) / (used.scale * used.scale) : 0.0;
  const int slot = frames_++ % 3;
  traceAllMs_[slot] = traceAll;
  imageMs_[slot] = image;
  const double traceAllMs = frames_ < 3 ? traceAll : median3(traceAllMs_);
  const double imageMs = frames_ < 3 ? image : median3(imageMs_);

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
  return next;
}

}  // namespace terra
