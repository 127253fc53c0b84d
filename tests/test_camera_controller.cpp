// The explorer's camera logic: eye height over a known heightmap, slope following
// without overshoot or jitter, never below the ground, fly-mode motion.
#include <gtest/gtest.h>

#include <cmath>

#include "viewer/camera_controller.h"
#include "terrain/heightfield.h"
#include "test_util.h"

using namespace terra;

namespace {

// A ramp rising 0.5 m per metre along -z (north), sampled as a heightfield.
struct Ramp {
  Heightfield hf;
  TerrainFrame frame;
  Ramp() {
    TerrainDesc d;
    d.sizeMetres = {1000.0, 1000.0};
    d.heightRangeMetres = {0.0, 1.0};
    hf = makeFlatHeightfield(101, 101, 0.0f);
    TerrainFrame f0 = TerrainFrame::from(d, hf);
    for (int z = 0; z < 101; ++z)
      for (int x = 0; x < 101; ++x)
        hf.values[size_t(z) * 101 + x] = float(0.5 * (500.0 - (f0.minCorner.y + z * 10.0)));
    hf.rehash();
    frame = TerrainFrame::from(d, hf);
  }
  double height(double x, double z) const { return surfaceHeight(hf, frame, x, z); }
};

}  // namespace

TEST(CameraController, WalkModeSettlesAtEyeHeightOverKnownTerrain) {
  Heightfield hf = test::randomHeightfield(65, 65, 4);
  TerrainDesc d;
  d.sizeMetres = {640.0, 640.0};
  d.heightRangeMetres = {0.0, 50.0};
  TerrainFrame f = TerrainFrame::from(d, hf);
  CameraDesc start;
  start.position = {12.0, 300.0, -30.0};
  CameraController cam(start, [&](double x, double z) { return surfaceHeight(hf, f, x, z); });
  cam.setMode(CameraController::Mode::Walk);
  for (int i = 0; i < 300; ++i) cam.update({}, 1.0 / 60.0);
  EXPECT_NEAR(cam.position().y, surfaceHeight(hf, f, 12.0, -30.0) + cam.eyeHeight, 1e-3);
  EXPECT_DOUBLE_EQ(cam.position().x, 12.0);  // standing still
}

TEST(CameraController, WalkingUpASlopeFollowsItSmoothlyAndNeverDipsBelow) {
  Ramp ramp;
  CameraDesc start;
  start.position = {0.0, ramp.height(0.0, 200.0) + 1.8, 200.0};
  CameraController cam(start, [&](double x, double z) { return ramp.height(x, z); });
  cam.setMode(CameraController::Mode::Walk);
  MoveInput in;
  in.forward = 1.0;  // north: uphill
  double prevY = cam.position().y, prevDy = 0.0;
  double maxJerk = 0.0;
  for (int i = 0; i < 600; ++i) {
    cam.update(in, 1.0 / 60.0);
    const glm::dvec3 p = cam.position();
    const double g = ramp.height(p.x, p.z);
    ASSERT_GE(p.y, g + cam.minClearance - 1e-9) << i;
    const double dy = p.y - prevY;
    if (i > 30) {
      maxJerk = std::max(maxJerk, std::abs(dy - prevDy));
      EXPECT_GT(dy, 0.0) << "eye must rise monotonically uphill, frame " << i;
      // The ground's rise is fed forward: on a steady slope the eye keeps its height.
      if (i > 60) EXPECT_NEAR(p.y - g, cam.eyeHeight, 0.05) << i;
    }
    prevY = p.y;
    prevDy = dy;
  }
  // Crossing a cell edge every 15 frames must not jolt the eye: the per-frame change of
  // vertical speed stays tiny compared with the climb per frame (0.33 m).
  EXPECT_LT(maxJerk, 0.01);
}

TEST(CameraController, FlyModeMovesAlongViewAndUp) {
  CameraDesc start;
  start.position = {0.0, 100.0, 0.0};
  start.yawDeg = 90.0;  // east
  CameraController cam(start, {});
  MoveInput in;
  in.forward = 1.0;
  cam.update(in, 1.0);
  EXPECT_NEAR(cam.position().x, cam.speed, 1e-9);
  EXPECT_NEAR(cam.position().z, 0.0, 1e-9);
  in = {};
  in.up = 1.0;
  in.run = true;
  cam.update(in, 0.5);
  EXPECT_NEAR(cam.position().y, 100.0 + cam.speed * cam.runFactor * 0.5, 1e-9);
  in = {};
  in.pitchDeltaDeg = 200.0;  // clamps
  cam.update(in, 0.1);
  EXPECT_DOUBLE_EQ(cam.pitchDeg(), 89.0);
}

TEST(CameraController, FlyModeCannotGoThroughTheGround) {
  CameraDesc start;
  start.position = {0.0, 5.0, 0.0};
  start.pitchDeg = -89.0;
  CameraController cam(start, [](double, double) { return 0.0; });
  MoveInput in;
  in.forward = 1.0;
  for (int i = 0; i < 100; ++i) cam.update(in, 0.1);
  EXPECT_GE(cam.position().y, cam.minClearance);
}

TEST(CameraController, LookAtBecomesYawAndPitch) {
  CameraDesc d;
  d.position = {0, 0, 0};
  d.hasLookAt = true;
  d.lookAt = {1, 1, 0};  // east, 45 degrees up
  CameraController cam(d, {});
  EXPECT_NEAR(cam.yawDeg(), 90.0, 1e-9);
  EXPECT_NEAR(cam.pitchDeg(), 45.0, 1e-9);
}
