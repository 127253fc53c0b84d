#include "viewer/camera_controller.h"

#include <algorithm>
#include <cmath>

namespace terra {

CameraController::CameraController(const CameraDesc& d, GroundFn ground)
    : ground_(std::move(ground)) {
  position_ = d.position;
  if (d.hasLookAt) {
    const glm::dvec3 f = glm::normalize(d.lookAt - d.position);
    yawDeg_ = glm::degrees(std::atan2(f.x, -f.z));
    pitchDeg_ = glm::degrees(std::asin(std::clamp(f.y, -1.0, 1.0)));
  } else {
    yawDeg_ = d.yawDeg;
    pitchDeg_ = d.pitchDeg;
  }
}

void CameraController::setMode(Mode m) {
  mode_ = m;
  verticalVelocity_ = 0.0;
  groundRate_ = 0.0;
}

bool CameraController::update(const MoveInput& in, double dt) {
  const glm::dvec3 before = position_;
  const double yawBefore = yawDeg_, pitchBefore = pitchDeg_;
  yawDeg_ = std::fmod(yawDeg_ + in.yawDeltaDeg, 360.0);
  pitchDeg_ = std::clamp(pitchDeg_ + in.pitchDeltaDeg, -89.0, 89.0);
  double v = speed * (in.run ? runFactor : 1.0) * (in.slow ? slowFactor : 1.0);
  const double yaw = glm::radians(yawDeg_), pitch = glm::radians(pitchDeg_);
  glm::dvec3 forward, right(std::cos(yaw), 0.0, std::sin(yaw));
  if (mode_ == Mode::Fly)
    forward = {std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
  else
    forward = {std::sin(yaw), 0.0, -std::cos(yaw)};  // walking stays level
  glm::dvec3 move = forward * in.forward + right * in.right;
  if (mode_ == Mode::Fly) move.y += in.up;
  if (glm::length(move) > 1.0) move = glm::normalize(move);
  const double groundBefore = ground_ ? ground_(position_.x, position_.z) : 0.0;
  position_ += move * (v * dt);

  if (ground_) {
    const double g = ground_(position_.x, position_.z);
    if (mode_ == Mode::Walk && dt > 0.0) {
      // Feed-forward: the ground's rate of rise under the walker, low-passed with the
      // follow time so that the kinks of the bilinear surface at cell edges do not
      // jolt the eye; on a steady slope it converges to the slope's rate, so the eye
      // does not lag behind (or sink into) the hill.
      const double rate = (g - groundBefore) / dt;
      groundRate_ +=
          (rate - groundRate_) * (1.0 - std::exp(-dt / std::max(followTimeSeconds, 1e-3)));
      if (glm::length(move) == 0.0) groundRate_ = 0.0;  // standing still: nothing to follow
      // Feedback: a critically damped spring pulls what is left of the error to zero,
      // without overshoot.
      const double target = g + eyeHeight;
      const double w = 2.0 / std::max(followTimeSeconds, 1e-3);
      const double x = position_.y + groundRate_ * dt - target;
      const double e = std::exp(-w * dt);  // exact step of x'' = -w^2 x - 2 w x'
      const double c1 = x, c2 = verticalVelocity_ + w * x;
      const double xNew = (c1 + c2 * dt) * e;
      verticalVelocity_ = (c2 - w * (c1 + c2 * dt)) * e;
      position_.y = target + xNew;
    }
    if (position_.y < g + minClearance) {
      position_.y = g + minClearance;
      verticalVelocity_ = std::max(verticalVelocity_, 0.0);
    }
  }
  // Sub-millimetre settling of the walk spring is not movement: it must not restart the
  // viewer's progressive refinement every frame.
  return glm::length(position_ - before) > 2e-3 || yawDeg_ != yawBefore || pitchDeg_ != pitchBefore;
}

CameraDesc CameraController::desc(double fovYDeg) const {
  CameraDesc d;
  d.position = position_;
  d.yawDeg = yawDeg_;
  d.pitchDeg = pitchDeg_;
  d.fovYDeg = fovYDeg;
  return d;
}

}  // namespace terra
