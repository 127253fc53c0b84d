// The viewer's temporal reprojection (render/reprojection.h) on the default scene: with
// the camera still, four interleaved quarter frames rebuild the full frame; moving, the
// reprojected frame is much nearer the full frame than the quarter frame interpolated
// alone, and a camera that jumps somewhere new does not drag the old view along.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gl/gl.h"
#include "gl_fixture.h"
#include "render/reprojection.h"
#include "test_util.h"

using namespace terra;

namespace {

constexpr int kWidth = 320, kHeight = 180;

std::vector<float> readRgba(unsigned texture, int w, int h) {
  std::vector<float> rgba(size_t(w) * h * 4);
  glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, GLsizei(rgba.size() * sizeof(float)),
                    rgba.data());
  return rgba;
}

// Every pixel traced, as the viewer's refinement traces its first sample.
std::vector<float> fullFrame(Renderer& r, const Scene& scene) {
  r.renderSample(scene, kWidth, kHeight, 0);
  return readRgba(r.radianceTexture(), kWidth, kHeight);
}

// The mean over pixels of |a - b| / (|b| + 0.02), in RGB: a relative error that does not
// blow up in the dark.
double meanRelativeError(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    if (i % 4 != 3) sum += std::abs(a[i] - b[i]) / (std::abs(b[i]) + 0.02);
  return sum / (double(a.size()) * 0.75);
}

struct Fixture {
  LoadedScene loaded = loadSceneAssets(test::sourcePath("scenes/default.json"));
  Renderer& renderer = test::sharedRenderer();
  Fixture() {
    loaded.scene.render.width = kWidth;
    loaded.scene.render.height = kHeight;
    // Yaw and pitch instead of the file's look_at, so that the tests can turn the camera.
    CameraDesc& c = loaded.scene.camera;
    const glm::dvec3 d = glm::normalize(c.lookAt - c.position);
    c.yawDeg = glm::degrees(std::atan2(d.x, -d.z));
    c.pitchDeg = glm::degrees(std::asin(d.y));
    c.hasLookAt = false;
    renderer.setTerrain(loaded.terrain);
    renderer.setSky(loaded.sky, loaded.scene);
  }
};

}  // namespace

TEST(Reprojection, FourStillFramesRebuildTheFullFrame) {
  Fixture f;
  const Scene& scene = f.loaded.scene;
  const std::vector<float> full = fullFrame(f.renderer, scene);
  Reprojection reprojection;
  double afterOne = 0.0;
  for (int k = 0; k < 4; ++k) {
    reprojection.frame(f.renderer, scene, kWidth, kHeight);
    if (k == 0)
      afterOne = meanRelativeError(readRgba(reprojection.texture(), kWidth, kHeight), full);
  }
  const std::vector<float> rebuilt = readRgba(reprojection.texture(), kWidth, kHeight);
  // The quarter frames filter textures by derivatives across two pixels, halved: not the
  // full frame's to the bit, but within a small fraction of a per cent.
  int off = 0;
  for (size_t i = 0; i < full.size(); ++i)
    if (i % 4 != 3 && std::abs(rebuilt[i] - full[i]) > 0.005f * full[i] + 1e-4f) ++off;
  const double error = meanRelativeError(rebuilt, full);
  std::printf("still: mean relative error after one frame %.5f, after four %.6f; %d values off\n",
              afterOne, error, off);
  EXPECT_LT(error, 1e-3);
  EXPECT_LT(off, int(full.size() / 1000));
  EXPECT_GT(afterOne, 10.0 * error) << "one quarter frame alone should be far less exact";
}

TEST(Reprojection, MovingItStaysNearTheFullFrameWhereInterpolationAloneDoesNot) {
  Fixture f;
  Scene scene = f.loaded.scene;
  Reprojection reprojection, interpolationOnly;
  double reprojected = 0.0, interpolated = 0.0;
  int measured = 0;
  // Flying at 2 m a frame (60 m/s at 30 frames a second) while turning 0.3 degrees a
  // frame (a pixel and a bit at this size): 12 frames.
  for (int k = 0; k < 12; ++k) {
    scene.camera.position += glm::dvec3(2.0, 0.0, -2.0) * (1.0 / std::sqrt(2.0));
    scene.camera.yawDeg += 0.3;
    reprojection.frame(f.renderer, scene, kWidth, kHeight);
    const std::vector<float> mine = readRgba(reprojection.texture(), kWidth, kHeight);
    interpolationOnly.reset();
    interpolationOnly.frame(f.renderer, scene, kWidth, kHeight);
    const std::vector<float> spatial = readRgba(interpolationOnly.texture(), kWidth, kHeight);
    const std::vector<float> full = fullFrame(f.renderer, scene);
    if (k >= 4) {  // once the history holds every pixel of the block
      reprojected += meanRelativeError(mine, full);
      interpolated += meanRelativeError(spatial, full);
      ++measured;
    }
  }
  reprojected /= measured;
  interpolated /= measured;
  std::printf("moving: mean relative error %.5f reprojected, %.5f interpolated alone\n",
              reprojected, interpolated);
  EXPECT_LT(reprojected, 0.5 * interpolated);
}

TEST(Reprojection, AJumpToANewViewDropsTheOldOne) {
  Fixture f;
  Scene scene = f.loaded.scene;
  Reprojection reprojection;
  for (int k = 0; k < 4; ++k) reprojection.frame(f.renderer, scene, kWidth, kHeight);
  // Turned round: nothing of the old view lies on the new rays (bar the sky), so the
  // frame is what the quarter frame interpolates to, not the old image.
  scene.camera.yawDeg += 180.0;
  reprojection.frame(f.renderer, scene, kWidth, kHeight);
  const std::vector<float> mine = readRgba(reprojection.texture(), kWidth, kHeight);
  Reprojection fresh;
  fresh.frame(f.renderer, scene, kWidth, kHeight);
  const std::vector<float> spatial = readRgba(fresh.texture(), kWidth, kHeight);
  const std::vector<float> full = fullFrame(f.renderer, scene);
  const double mineError = meanRelativeError(mine, full),
               spatialError = meanRelativeError(spatial, full);
  std::printf("turned: mean relative error %.5f, interpolated alone %.5f\n", mineError,
              spatialError);
  EXPECT_LT(mineError, 1.2 * spatialError);
}
