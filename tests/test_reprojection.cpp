// The viewer's temporal reprojection (render/reprojection.h) on the alpine afternoon
// (scenes/tests/alpine_afternoon.json, the default scene these tolerances were measured
// on; on today's default, the eroded range, every figure below is a little weaker, see
// docs/benchmarks.md "The default scene on the eroded range"): with
// the camera still, block^2 interleaved frames rebuild the full frame, in each block
// size; moving, the reprojected frame is much nearer the full frame than the interleaved
// frame interpolated alone, sparser blocks beat a lower resolution that traces as many
// pixels, and a camera that jumps somewhere new does not drag the old view along.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "gl/gl.h"
#include "gl_fixture.h"
#include "render/reprojection.h"
#include "test_util.h"

using namespace terra;

namespace {

constexpr int kWidth = 288, kHeight = 180;  // a whole number of blocks of every side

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

// Flying at 2 m a frame (60 m/s at 30 frames a second) while turning 0.3 degrees a
// frame (a pixel and a bit at this size).
void flyAndTurn(Scene& scene) {
  scene.camera.position += glm::dvec3(2.0, 0.0, -2.0) * (1.0 / std::sqrt(2.0));
  scene.camera.yawDeg += 0.3;
}

// An RGBA image of w x h resampled bilinearly to outW x outH (pixel centres aligned), as
// the display pass scales a frame of a lower resolution up to the window.
std::vector<float> upscaleBilinear(const std::vector<float>& rgba, int w, int h, int outW,
                                   int outH) {
  std::vector<float> out(size_t(outW) * outH * 4);
  for (int y = 0; y < outH; ++y)
    for (int x = 0; x < outW; ++x) {
      const double sx = std::clamp((x + 0.5) * w / outW - 0.5, 0.0, w - 1.0);
      const double sy = std::clamp((y + 0.5) * h / outH - 0.5, 0.0, h - 1.0);
      const int x0 = int(sx), y0 = int(sy), x1 = std::min(x0 + 1, w - 1),
                y1 = std::min(y0 + 1, h - 1);
      const double fx = sx - x0, fy = sy - y0;
      for (int c = 0; c < 4; ++c) {
        auto at = [&](int xx, int yy) { return double(rgba[(size_t(yy) * w + xx) * 4 + c]); };
        out[(size_t(y) * outW + x) * 4 + c] =
            float((1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
                  fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1)));
      }
    }
  return out;
}

struct Fixture {
  LoadedScene loaded = loadSceneAssets(test::sourcePath("scenes/tests/alpine_afternoon.json"));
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

class ReprojectionBlock : public ::testing::TestWithParam<int> {};

TEST_P(ReprojectionBlock, StillFramesRebuildTheFullFrame) {
  const int block = GetParam();
  Fixture f;
  const Scene& scene = f.loaded.scene;
  const std::vector<float> full = fullFrame(f.renderer, scene);
  Reprojection reprojection;
  double afterOne = 0.0;
  for (int k = 0; k < block * block; ++k) {
    reprojection.frame(f.renderer, scene, kWidth, kHeight, block);
    if (k == 0)
      afterOne = meanRelativeError(readRgba(reprojection.texture(), kWidth, kHeight), full);
  }
  const std::vector<float> rebuilt = readRgba(reprojection.texture(), kWidth, kHeight);
  // The interleaved frames filter textures by derivatives across `block` pixels, divided
  // by it: not the full frame's to the bit, but nearly all within half a per cent.
  int off = 0;
  for (size_t i = 0; i < full.size(); ++i)
    if (i % 4 != 3 && std::abs(rebuilt[i] - full[i]) > 0.005f * full[i] + 1e-4f) ++off;
  const double error = meanRelativeError(rebuilt, full);
  std::printf(
      "still, %dx%d: mean relative error after one frame %.5f, after %d %.6f; %d values off\n",
      block, block, afterOne, block * block, error, off);
  EXPECT_LT(error, 1e-3);
  EXPECT_LT(off, int(full.size() / 500));
  EXPECT_GT(afterOne, 10.0 * error) << "one interleaved frame alone should be far less exact";
}

TEST(Reprojection, MovingItStaysNearTheFullFrameWhereInterpolationAloneDoesNot) {
  Fixture f;
  Scene scene = f.loaded.scene;
  Reprojection reprojection, interpolationOnly;
  double reprojected = 0.0, interpolated = 0.0;
  int measured = 0;
  for (int k = 0; k < 12; ++k) {
    flyAndTurn(scene);
    reprojection.frame(f.renderer, scene, kWidth, kHeight, 2);
    if (k < 4) continue;  // until the history holds every pixel of the block
    const std::vector<float> mine = readRgba(reprojection.texture(), kWidth, kHeight);
    interpolationOnly.reset();
    interpolationOnly.frame(f.renderer, scene, kWidth, kHeight, 2);
    const std::vector<float> spatial = readRgba(interpolationOnly.texture(), kWidth, kHeight);
    const std::vector<float> full = fullFrame(f.renderer, scene);
    reprojected += meanRelativeError(mine, full);
    interpolated += meanRelativeError(spatial, full);
    ++measured;
  }
  reprojected /= measured;
  interpolated /= measured;
  std::printf("moving: mean relative error %.5f reprojected, %.5f interpolated alone\n",
              reprojected, interpolated);
  EXPECT_LT(reprojected, 0.5 * interpolated);
}

// What the viewer does with a view too costly for half resolution in 2x2 blocks: at the
// same count of pixels traced, sparser blocks at a higher resolution stay nearer the full
// frame than 2x2 blocks at a lower one, upscaled (the history keeps detail that the
// lower resolution never had).
TEST(Reprojection, SparseBlocksBeatALowerResolutionAtTheSameCost) {
  for (int block : {3, 4}) {
    Fixture f;
    Scene scene = f.loaded.scene;
    Reprojection sparse, lower;
    // The lower resolution that traces as many pixels in 2x2 blocks.
    const int lowW = kWidth * 2 / block, lowH = kHeight * 2 / block;
    double sparseError = 0.0, lowerError = 0.0;
    int measured = 0;
    for (int k = 0; k < block * block + 8; ++k) {
      flyAndTurn(scene);
      sparse.frame(f.renderer, scene, kWidth, kHeight, block);
      lower.frame(f.renderer, scene, lowW, lowH, 2);
      if (k < block * block) continue;
      const std::vector<float> full = fullFrame(f.renderer, scene);
      sparseError += meanRelativeError(readRgba(sparse.texture(), kWidth, kHeight), full);
      lowerError += meanRelativeError(
          upscaleBilinear(readRgba(lower.texture(), lowW, lowH), lowW, lowH, kWidth, kHeight),
          full);
      ++measured;
    }
    sparseError /= measured;
    lowerError /= measured;
    std::printf(
        "moving, %dx%d blocks at %dx%d: mean relative error %.5f; 2x2 at %dx%d, upscaled: %.5f\n",
        block, block, kWidth, kHeight, sparseError, lowW, lowH, lowerError);
    EXPECT_LT(sparseError, 0.9 * lowerError) << block << "x" << block;
  }
}

INSTANTIATE_TEST_SUITE_P(Blocks, ReprojectionBlock,
                         ::testing::Range(Reprojection::kMinBlock, Reprojection::kMaxBlock + 1));

// The viewer changes the block's side with the frame rate: the history of one side
// carries into frames of another.
TEST(Reprojection, ItCarriesTheHistoryAcrossAChangeOfBlock) {
  Fixture f;
  const Scene& scene = f.loaded.scene;
  const std::vector<float> full = fullFrame(f.renderer, scene);
  Reprojection reprojection, fresh;
  for (int k = 0; k < 4; ++k) reprojection.frame(f.renderer, scene, kWidth, kHeight, 2);
  reprojection.frame(f.renderer, scene, kWidth, kHeight, 4);
  fresh.frame(f.renderer, scene, kWidth, kHeight, 4);
  const double carried = meanRelativeError(readRgba(reprojection.texture(), kWidth, kHeight), full);
  const double alone = meanRelativeError(readRgba(fresh.texture(), kWidth, kHeight), full);
  std::printf("2x2 then 4x4: mean relative error %.6f, 4x4 alone %.5f\n", carried, alone);
  EXPECT_LT(carried, 1e-3);
  EXPECT_GT(alone, 10.0 * carried);
}

TEST(Reprojection, AJumpToANewViewDropsTheOldOne) {
  Fixture f;
  Scene scene = f.loaded.scene;
  Reprojection reprojection;
  for (int k = 0; k < 4; ++k) reprojection.frame(f.renderer, scene, kWidth, kHeight, 2);
  // Turned round: nothing of the old view lies on the new rays (bar the sky), so the
  // frame is what the interleaved frame interpolates to, not the old image.
  scene.camera.yawDeg += 180.0;
  reprojection.frame(f.renderer, scene, kWidth, kHeight, 2);
  const std::vector<float> mine = readRgba(reprojection.texture(), kWidth, kHeight);
  Reprojection fresh;
  fresh.frame(f.renderer, scene, kWidth, kHeight, 2);
  const std::vector<float> spatial = readRgba(fresh.texture(), kWidth, kHeight);
  const std::vector<float> full = fullFrame(f.renderer, scene);
  const double mineError = meanRelativeError(mine, full),
               spatialError = meanRelativeError(spatial, full);
  std::printf("turned: mean relative error %.5f, interpolated alone %.5f\n", mineError,
              spatialError);
  EXPECT_LT(mineError, 1.2 * spatialError);
}

// A frame out of time (a budget of 0) traces its first band of rows alone and takes the
// rest from the history; the next one traces the next band. With the camera still and the
// sun made twice as bright, a pixel can change only where its band was traced: after
// frame j exactly the first j bands have changed (where the sun lights them), and the
// others hold the history (within 0.1%: its depths carried through float rounding).
TEST(Reprojection, AFrameOutOfTimeTracesBandsInTurnAndKeepsTheRestFromTheHistory) {
  Fixture f;
  Scene scene = f.loaded.scene;
  scene.camera.pitchDeg -= 25.0;  // sunlit ground in every band
  Reprojection reprojection;
  for (int k = 0; k < 4; ++k) reprojection.frame(f.renderer, scene, kWidth, kHeight, 2);
  EXPECT_EQ(reprojection.lastTracedFraction(), 1.0);
  const std::vector<float> before = readRgba(reprojection.texture(), kWidth, kHeight);
  scene.sun.intensity *= 2.0;
  const int rows = kHeight / 2, bandRows = (rows + Reprojection::kBands - 1) / Reprojection::kBands;
  for (int j = 1; j <= Reprojection::kBands; ++j) {
    reprojection.frame(f.renderer, scene, kWidth, kHeight, 2, 0.0);
    const int bandRowsNow = std::min(rows, j * bandRows) - (j - 1) * bandRows;
    EXPECT_NEAR(reprojection.lastTracedFraction(), double(bandRowsNow) / rows, 1e-12) << j;
    const std::vector<float> now = readRgba(reprojection.texture(), kWidth, kHeight);
    // Per band, the pixels that changed and those that show a surface (the sky stays).
    std::vector<int> changed(Reprojection::kBands, 0), surfaces(Reprojection::kBands, 0);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const size_t i = (size_t(y) * kWidth + x) * 4;
        bool same = true;
        for (int c = 0; c < 3; ++c)
          same = same && std::abs(now[i + c] - before[i + c]) <= 1e-3f * before[i + c];
        if (!same) ++changed[(y / 2) / bandRows];
        if (before[i + 3] >= 0.0f) ++surfaces[(y / 2) / bandRows];
      }
    std::printf("after frame %d out of time: pixels changed per band %d %d %d %d\n", j, changed[0],
                changed[1], changed[2], changed[3]);
    for (int band = 0; band < Reprojection::kBands; ++band) {
      if (band < j)
        EXPECT_GT(changed[band], surfaces[band] / 16) << "band " << band << " after frame " << j;
      else
        EXPECT_EQ(changed[band], 0) << "band " << band << " after frame " << j;
    }
  }
}

// Flying and turning with one frame in four out of time (a quarter of its rows traced):
// the bands left come from the history, reprojected by its own depths, and stay much
// nearer the full frame than the frame interpolated alone, and near the frames that
// traced every band.
TEST(Reprojection, MovingFramesOutOfTimeStayNearTheFullFrame) {
  Fixture f;
  Scene scene = f.loaded.scene;
  Reprojection cut, whole, interpolationOnly;
  double cutError = 0.0, wholeError = 0.0, interpolated = 0.0;
  int measured = 0;
  for (int k = 0; k < 16; ++k) {
    flyAndTurn(scene);
    cut.frame(f.renderer, scene, kWidth, kHeight, 2,
              k % 4 == 1 ? 0.0 : std::numeric_limits<double>::infinity());
    whole.frame(f.renderer, scene, kWidth, kHeight, 2);
    if (k < 4 || k % 4 != 1) continue;
    ASSERT_LT(cut.lastTracedFraction(), 0.5);
    const std::vector<float> full = fullFrame(f.renderer, scene);
    cutError += meanRelativeError(readRgba(cut.texture(), kWidth, kHeight), full);
    wholeError += meanRelativeError(readRgba(whole.texture(), kWidth, kHeight), full);
    interpolationOnly.reset();
    interpolationOnly.frame(f.renderer, scene, kWidth, kHeight, 2);
    interpolated += meanRelativeError(readRgba(interpolationOnly.texture(), kWidth, kHeight), full);
    ++measured;
  }
  cutError /= measured;
  wholeError /= measured;
  interpolated /= measured;
  std::printf(
      "moving, one frame in four out of time: mean relative error %.5f; every band traced "
      "%.5f; interpolated alone %.5f\n",
      cutError, wholeError, interpolated);
  EXPECT_LT(cutError, 0.6 * interpolated);
  EXPECT_LT(cutError, 1.6 * wholeError);
}

// The viewer's frame sizes: whole blocks, at least what was asked, and no side (or side
// over the block) a power of two, where llvmpipe would compile another variant of the
// resolve in the middle of a walk.
TEST(Reprojection, ImageSizesAreWholeBlocksAndNoPowersOfTwo) {
  auto powerOfTwo = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  for (int block = Reprojection::kMinBlock; block <= Reprojection::kMaxBlock; ++block)
    for (int side = 1; side <= 2100; ++side) {
      const glm::ivec2 size = Reprojection::imageSize(side, side, block);
      ASSERT_GE(size.x, side);
      ASSERT_EQ(size.x % block, 0) << side << " in " << block;
      ASSERT_FALSE(powerOfTwo(size.x) || powerOfTwo(size.x / block)) << side << " in " << block;
      ASSERT_LE(size.x, side + 3 * block) << side << " in " << block;
    }
  EXPECT_EQ(Reprojection::imageSize(480, 270, 2), glm::ivec2(480, 270));
  // 512 is one, and 516 = 4 x 129 is not; 288 = 4 x 72 is neither.
  EXPECT_EQ(Reprojection::imageSize(512, 288, 4), glm::ivec2(516, 288));
}
