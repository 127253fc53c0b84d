// Image I/O: round trips through every format the renderer reads and writes, atomic
// writes, and heightmap value conventions.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/image_io.h"
#include "core/mip_chain.h"
#include "core/tonemap.h"
#include "terrain/heightfield.h"
#include "test_util.h"

using namespace terra;
namespace fs = std::filesystem;

namespace {

Image ramp(int w, int h, int ch) {
  Image img = makeImage(w, h, ch);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(i % 251) / 250.0f;
  return img;
}

size_t filesIn(const fs::path& dir) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

void writeRaw(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Writes samples with OIIO directly in a given storage type.
void writeTyped(const std::string& path, const std::vector<float>& v, int w, int h,
                OIIO::TypeDesc type) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, 1, type);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, v.data()));
  out->close();
}

}  // namespace

TEST(ImageIO, Png8RoundTripWithinHalfAStep) {
  test::TempDir dir;
  Image img = ramp(37, 11, 3);
  writePng8(dir.file("a.png"), img);
  ImageFileInfo info;
  Image back = readImage(dir.file("a.png"), &info);
  EXPECT_EQ(info.bitsPerSample, 8);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 255 + 1e-6);
}

TEST(ImageIO, Png16AndExrRoundTrip) {
  test::TempDir dir;
  Image img = ramp(19, 23, 1);
  writePng16(dir.file("h.png"), img);
  Image back = readImage(dir.file("h.png"));
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 65535 + 1e-7);

  Image rgb = ramp(8, 5, 3);
  for (float& v : rgb.pixels) v *= 1000.0f;  // HDR values survive
  ImageMetadata meta;
  meta.strings.push_back({"terramarch:scene", "unit"});
  meta.floats.push_back({"terramarch:camera_position", {1.0f, 2.0f, 3.0f}});
  writeExr(dir.file("x.exr"), rgb, meta);
  Image e = readImage(dir.file("x.exr"));
  for (size_t i = 0; i < rgb.pixels.size(); ++i) EXPECT_EQ(e.pixels[i], rgb.pixels[i]);
  auto in = OIIO::ImageInput::open(dir.file("x.exr"));
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_string_attribute("terramarch:scene"), "unit");
}

TEST(ImageIO, WritesAreAtomicAndFailuresLeaveNothing) {
  test::TempDir dir;
  writePng8(dir.file("keep.png"), ramp(4, 4, 3));
  EXPECT_EQ(filesIn(dir.path()), 1u);  // no temporary left behind
  EXPECT_THROW(writePng8(dir.file("missing/dir/x.png"), ramp(4, 4, 3)), InputError);
  EXPECT_EQ(filesIn(dir.path()), 1u);
}

TEST(ImageIO, MissingCorruptAndEmptyFilesAreInputErrors) {
  test::TempDir dir;
  EXPECT_THROW(readImage(dir.file("none.png")), InputError);
  writeRaw(dir.file("corrupt.png"), "\x89PNG\r\n\x1a\n garbage that is not a png");
  EXPECT_THROW(readImage(dir.file("corrupt.png")), InputError);
  writeRaw(dir.file("empty.png"), "");
  EXPECT_THROW(readImage(dir.file("empty.png")), InputError);
  try {
    readImage(dir.file("none.png"));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.png"), std::string::npos);
  }
}

TEST(Heightfield, IntegerFormatsNormaliseFloatFormatsKeepValues) {
  test::TempDir dir;
  const int w = 5, h = 3;
  std::vector<float> v(size_t(w) * h);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i) / float(v.size() - 1);
  writeTyped(dir.file("h8.png"), v, w, h, OIIO::TypeDesc::UINT8);
  writeTyped(dir.file("h16.tif"), v, w, h, OIIO::TypeDesc::UINT16);
  std::vector<float> metres(v);
  for (float& m : metres) m = m * 1234.5f - 10.0f;
  writeTyped(dir.file("h32.tif"), metres, w, h, OIIO::TypeDesc::FLOAT);
  writeTyped(dir.file("hh.exr"), metres, w, h, OIIO::TypeDesc::HALF);

  Heightfield a = loadHeightfield(dir.file("h8.png"));
  Heightfield b = loadHeightfield(dir.file("h16.tif"));
  Heightfield c = loadHeightfield(dir.file("h32.tif"));
  Heightfield d = loadHeightfield(dir.file("hh.exr"));
  ASSERT_EQ(a.width, w);
  ASSERT_EQ(a.height, h);
  for (size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(a.values[i], v[i], 0.5 / 255 + 1e-6);
    EXPECT_NEAR(b.values[i], v[i], 0.5 / 65535 + 1e-7);
    EXPECT_EQ(c.values[i], metres[i]);
    EXPECT_NEAR(d.values[i], metres[i], std::abs(metres[i]) * 1e-3 + 1e-3);
  }
  EXPECT_NE(a.contentHash, b.contentHash);
}

TEST(Heightfield, NonSquareNonPowerOfTwoMapsLoad) {
  test::TempDir dir;
  Heightfield hf = test::randomHeightfield(37, 19, 5);
  test::writeHeightfieldPng16(dir.file("odd.png"), hf);
  Heightfield back = loadHeightfield(dir.file("odd.png"));
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 19);
}

TEST(Heightfield, TooSmallMapIsAnInputError) {
  test::TempDir dir;
  writeTyped(dir.file("one.png"), {0.5f}, 1, 1, OIIO::TypeDesc::UINT16);
  EXPECT_THROW(loadHeightfield(dir.file("one.png")), InputError);
}

namespace {

// Writes samples row by row with no header, in the given byte order.
template <typename T>
void writeRaw(const std::string& path, const std::vector<T>& samples, bool bigEndian) {
  std::ofstream out(path, std::ios::binary);
  for (T v : samples) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian) std::reverse(b, b + sizeof(T));
    out.write(reinterpret_cast<const char*>(b), sizeof(T));
  }
}

std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Heightfield, RawMapsLoadInEitherByteOrderWithTheirSizeInferredOrGiven) {
  test::TempDir dir;
  // 33 x 33, an engine's 2^n + 1: inferred from the file's size.
  std::vector<uint16_t> square(33 * 33);
  for (size_t i = 0; i < square.size(); ++i) square[i] = uint16_t(i * 60);
  writeRaw(dir.file("little.r16"), square, false);
  writeRaw(dir.file("big.r16"), square, true);
  const Heightfield little = loadHeightfield(dir.file("little.r16"));
  RawLayout bigLayout;
  bigLayout.byteOrder = ByteOrder::Big;
  const Heightfield big = loadHeightfield(dir.file("big.r16"), bigLayout);
  ASSERT_EQ(little.width, 33);
  ASSERT_EQ(little.height, 33);
  for (size_t i = 0; i < square.size(); ++i) {
    EXPECT_FLOAT_EQ(little.values[i], float(square[i]) / 65535.0f);
    EXPECT_EQ(big.values[i], little.values[i]);
  }
  // Read in the wrong order, the same file is another map: the order matters.
  EXPECT_NE(loadHeightfield(dir.file("big.r16")).contentHash, little.contentHash);

  // 40 x 20 floats in metres: not square, so only with its size.
  std::vector<float> wide(40 * 20);
  for (size_t i = 0; i < wide.size(); ++i) wide[i] = float(i) * 0.25f - 30.0f;
  writeRaw(dir.file("wide.r32"), wide, false);
  RawLayout wideLayout;
  wideLayout.size = {40, 20};
  const Heightfield w = loadHeightfield(dir.file("wide.r32"), wideLayout);
  EXPECT_EQ(w.width, 40);
  EXPECT_EQ(w.height, 20);
  EXPECT_EQ(w.values, wide);
  EXPECT_NE(inputErrorOf([&] { loadHeightfield(dir.file("wide.r32")); }).find("terrain.raw_size"),
            std::string::npos);
  RawLayout wrong;
  wrong.size = {40, 21};
  const std::string message = inputErrorOf([&] { loadHeightfield(dir.file("wide.r32"), wrong); });
  EXPECT_NE(message.find("wide.r32"), std::string::npos) << message;
  EXPECT_NE(message.find("40x21"), std::string::npos) << message;

  // An odd byte count, and a NaN sample, are refused with the file named.
  std::ofstream(dir.file("odd.r16"), std::ios::binary) << "abc";
  EXPECT_NE(inputErrorOf([&] { loadHeightfield(dir.file("odd.r16")); }).find("odd.r16"),
            std::string::npos);
  std::vector<float> poisoned(4 * 4, 1.0f);
  poisoned[5] = std::nanf("");
  writeRaw(dir.file("nan.r32"), poisoned, false);
  EXPECT_NE(inputErrorOf([&] { loadHeightfield(dir.file("nan.r32")); }).find("1,1"),
            std::string::npos);
}

// The material textures repeat across the ground: a tile's last column and row must
// continue into its first as smoothly as neighbouring columns do (a texture that did
// not drew a seam every texture_scale metres).
TEST(MaterialTextures, TileWithoutSeams) {
  for (const char* name : {"rock", "grass", "snow"}) {
    const Image img =
        readImage(test::sourcePath(std::string("textures/materials/") + name + ".png"));
    auto columnStep = [&](int a, int b) {
      double sum = 0.0;
      for (int y = 0; y < img.height; ++y)
        for (int c = 0; c < 3; ++c) sum += std::abs(img.at(a, y, c) - img.at(b, y, c));
      return sum / img.height;
    };
    auto rowStep = [&](int a, int b) {
      double sum = 0.0;
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < 3; ++c) sum += std::abs(img.at(x, a, c) - img.at(x, b, c));
      return sum / img.width;
    };
    double columns = 0.0, rows = 0.0;
    for (int i = 0; i + 1 < img.width; ++i) columns += columnStep(i, i + 1) / (img.width - 1);
    for (int i = 0; i + 1 < img.height; ++i) rows += rowStep(i, i + 1) / (img.height - 1);
    EXPECT_LT(columnStep(img.width - 1, 0), 1.5 * columns) << name;
    EXPECT_LT(rowStep(img.height - 1, 0), 1.5 * rows) << name;
  }
}

TEST(ToneMap, SrgbRoundTripAndAcesIsMonotone) {
  for (float x = 0.0f; x <= 1.0f; x += 0.01f) EXPECT_NEAR(srgbDecode(srgbEncode(x)), x, 1e-5);
  float prev = -1.0f;
  for (float x = 0.0f; x < 20.0f; x += 0.05f) {
    float y = acesFilmic(x);
    EXPECT_GE(y, prev);
    prev = y;
  }
  EXPECT_EQ(acesFilmic(0.0f), 0.0f);
}

// --- CPU mip chains (core/mip_chain.h), which the renderer uploads instead of asking the
// driver for them.

TEST(MipChain, LevelsAreSizedAsGlSizesThemAndEachKeepsTheMean) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{
           {1025, 1025}, {512, 512}, {3, 7}, {1, 5}, {1000, 3}, {1, 1}}) {
    Image img = makeImage(w, h, 2);
    uint32_t state = 12345u;
    for (float& v : img.pixels) {
      state = state * 1664525u + 1013904223u;
      v = float(state >> 8) / float(1u << 24) * 100.0f;
    }
    auto mean = [](const Image& i, int c) {
      double sum = 0.0;
      for (size_t p = 0; p < size_t(i.width) * i.height; ++p) sum += i.pixels[p * 2 + c];
      return sum / (double(i.width) * i.height);
    };
    std::vector<Image> chain = {img};
    for (Image& level : mipLevelsBelow(img.pixels.data(), w, h, 2))
      chain.push_back(std::move(level));
    ASSERT_EQ(int(chain.size()), mipLevelCount(std::max(w, h))) << w << "x" << h;
    for (size_t l = 1; l < chain.size(); ++l) {
      EXPECT_EQ(chain[l].width, std::max(1, chain[l - 1].width / 2))
          << w << "x" << h << " level " << l;
      EXPECT_EQ(chain[l].height, std::max(1, chain[l - 1].height / 2))
          << w << "x" << h << " level " << l;
      // Area averaging counts every texel above once, by its area: the mean stays.
      for (int c = 0; c < 2; ++c)
        EXPECT_NEAR(mean(chain[l], c), mean(img, c), 1e-4) << w << "x" << h << " level " << l;
    }
    EXPECT_EQ(chain.back().width, 1);
    EXPECT_EQ(chain.back().height, 1);
  }
}

TEST(MipChain, AnOddAxisWeighsItsTexelsByTheirOverlap) {
  // 5 texels onto 2: each covers 2.5 of them, sharing the middle one.
  Image row = makeImage(5, 1, 1);
  row.pixels = {1.0f, 2.0f, 4.0f, 8.0f, 16.0f};
  const Image half = halveImage(row);
  ASSERT_EQ(half.width, 2);
  EXPECT_NEAR(half.pixels[0], (1.0f + 2.0f + 0.5f * 4.0f) / 2.5f, 1e-6);
  EXPECT_NEAR(half.pixels[1], (0.5f * 4.0f + 8.0f + 16.0f) / 2.5f, 1e-5);
  // 3 onto 1: the plain mean, the last texel not dropped.
  Image three = makeImage(1, 3, 1);
  three.pixels = {0.0f, 3.0f, 6.0f};
  EXPECT_NEAR(halveImage(three).pixels[0], 3.0f, 1e-6);
  // A constant stays the constant.
  const Image constant = makeImage(37, 11, 3, 0.7f);
  for (const Image& level : mipLevelsBelow(constant.pixels.data(), 37, 11, 3))
    for (float v : level.pixels) EXPECT_NEAR(v, 0.7f, 1e-6);
}

TEST(MipChain, SrgbLevelsAverageInLinearLightAndLevelZeroKeepsTheBytes) {
  Image checker = makeImage(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) checker.at(x, y, c) = float((x + y) & 1);
  const std::vector<Srgb8Level> chain = srgb8MipChain(checker);
  ASSERT_EQ(chain.size(), 3u);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(chain[0].rgba[size_t(y * 4 + x) * 4], (x + y) & 1 ? 255 : 0);
  // Half the light: sRGB 0.735, byte 188 (an average of the encoded values gives 128).
  for (const Srgb8Level& level : {chain[1], chain[2]})
    for (size_t p = 0; p < level.rgba.size(); p += 4) {
      EXPECT_EQ(level.rgba[p], 188);
      EXPECT_EQ(level.rgba[p + 3], 255);
    }
  // Every 8-bit value survives level 0, and a grey image is spread to RGB.
  Image grey = makeImage(256, 1, 1);
  for (int i = 0; i < 256; ++i) grey.pixels[size_t(i)] = float(i) / 255.0f;
  const Srgb8Level level0 = srgb8MipChain(grey)[0];
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(level0.rgba[size_t(i) * 4 + c], i);
}
