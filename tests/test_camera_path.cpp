// Camera paths (src/scene/camera_path.h): through every key, smooth between them, still
// outside them, a straight line for keys evenly spaced on one; and the scene keys.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/camera_path.h"
#include "scene/scene.h"

using namespace terra;

TEST(CameraPath, PassesThroughEveryKeyAndHoldsOutsideThem) {
  const std::vector<CameraKey> keys = {{0.0, {0, 100, 0}, {0, 0, -100}},
                                       {1.0, {50, 120, 10}, {10, 0, -90}},
                                       {3.0, {80, 90, -40}, {30, 5, -120}},
                                       {4.5, {60, 150, -90}, {0, 0, -200}}};
  for (const CameraKey& k : keys) {
    const CameraKey at = evaluateCameraPath(keys, k.timeSeconds);
    EXPECT_NEAR(glm::length(at.position - k.position), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(at.lookAt - k.lookAt), 0.0, 1e-9);
  }
  EXPECT_EQ(evaluateCameraPath(keys, -5.0).position, keys.front().position);
  EXPECT_EQ(evaluateCameraPath(keys, 9.0).position, keys.back().position);
  // C1: the velocity just before and just after a key agree.
  for (double t : {1.0, 3.0}) {
    const double h = 1e-5;
    const glm::dvec3 before =
        (evaluateCameraPath(keys, t).position - evaluateCameraPath(keys, t - h).position) / h;
    const glm::dvec3 after =
        (evaluateCameraPath(keys, t + h).position - evaluateCameraPath(keys, t).position) / h;
    EXPECT_NEAR(glm::length(before - after), 0.0, 1e-2 * glm::length(before)) << t;
  }
  // Keys evenly spaced on a line, at even times: the camera moves along it at constant speed.
  const std::vector<CameraKey> line = {{0, {0, 0, 0}, {0, 0, -1}},
                                       {1, {10, 0, 0}, {10, 0, -1}},
                                       {2, {20, 0, 0}, {20, 0, -1}},
                                       {3, {30, 0, 0}, {30, 0, -1}}};
  for (double t = 0.0; t <= 3.0; t += 0.125)
    EXPECT_NEAR(evaluateCameraPath(line, t).position.x, 10.0 * t, 1e-9);
}

TEST(CameraPath, TheSceneEvaluatesItsPathAtItsTime) {
  const std::string keys =
      R"("path": [{"time": 0, "position": [0, 100, 0], "look_at": [0, 0, -100]},
                                        {"time": 2, "position": [100, 100, 0], "look_at": [100, 0, -100]}])";
  const Scene s = parseScene(R"({"camera": {"time": 1, )" + keys + "}}", "a.json", ".");
  EXPECT_NEAR(s.camera.position.x, 50.0, 1e-9);
  EXPECT_TRUE(s.camera.hasLookAt);
  EXPECT_NEAR(s.camera.lookAt.x, 50.0, 1e-9);
  const Scene moved = parseScene(R"({"camera": {)" + keys + "}}", "a.json", ".", {"camera.time=2"});
  EXPECT_NEAR(moved.camera.position.x, 100.0, 1e-9);
  try {
    parseScene(R"({"camera": {"path": [{"time": 1, "position": [0,0,0], "look_at": [1,0,0]},
                                        {"time": 1, "position": [1,0,0], "look_at": [2,0,0]}]}})",
               "a.json", ".");
    ADD_FAILURE() << "equal key times were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.path[1].time: keys must be in increasing time"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      parseScene(R"({"camera": {"path": [{"time": 0, "position": [0,0,0]}]}})", "a.json", "."),
      InputError);
}
