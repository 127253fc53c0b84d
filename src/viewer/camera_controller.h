// First-person camera for the explorer: fly and walk modes, pure CPU (no window, no GL)
// so that it is unit-tested. Walk mode keeps the eye at a set height above the bilinear
// terrain surface: the ground's rate of rise is fed forward (low-passed, so cell-edge
// kinks do not jolt) and a critically damped spring removes the remaining error, so the
// eye neither lags on slopes nor bobs; it never lets the eye below the surface.
#pragma once

#include <functional>
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace terra {

struct MoveInput {
  double forward = 0.0, right = 0.0, up = 0.0;    // each in [-1, 1] (W/S, D/A, Space/C)
  bool run = false, slow = false;                 // Shift, Ctrl
  double yawDeltaDeg = 0.0, pitchDeltaDeg = 0.0;  // mouse look this frame
};

class CameraController {
 public:
  enum class Mode { Fly, Walk };

  // groundHeight(x, z) gives the surface height in metres (e.g. terra::surfaceHeight).
  using GroundFn = std::function<double(double x, double z)>;

  CameraController() = default;
  CameraController(const CameraDesc& desc, GroundFn ground);

  void setGround(GroundFn ground) { ground_ = std::move(ground); }
  void setMode(Mode m);
  void toggleMode() { setMode(mode_ == Mode::Fly ? Mode::Walk : Mode::Fly); }
  Mode mode() const { return mode_; }

  // Advances by dt seconds. Returns true when the camera moved or turned.
  bool update(const MoveInput& in, double dt);

  CameraDesc desc(double fovYDeg) const;  // yaw/pitch form, for rendering and saving
  const glm::dvec3& position() const { return position_; }
  double yawDeg() const { return yawDeg_; }
  double pitchDeg() const { return pitchDeg_; }

  double speed = 40.0;              // metres per second, walking pace scaled for landscapes
  double runFactor = 5.0;           // Shift
  double slowFactor = 0.2;          // Ctrl
  double eyeHeight = 1.8;           // metres above the surface in walk mode
  double minClearance = 0.3;        // metres: the eye is never closer to the surface
  double followTimeSeconds = 0.15;  // walk mode: time constant of the height spring

 private:
  glm::dvec3 position_{0.0};
  double yawDeg_ = 0.0, pitchDeg_ = 0.0;
  double verticalVelocity_ = 0.0;  // walk mode spring state, m/s
  double groundRate_ = 0.0;        // walk mode: low-passed rise of the ground, m/s
  Mode mode_ = Mode::Fly;
  GroundFn ground_;
};

}  // namespace terra
