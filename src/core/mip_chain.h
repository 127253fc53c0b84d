// Mip chains built on the CPU by area averaging (a box filter over each texel's exact
// footprint in the level above).
//
// Why not glGenerateMipmap: llvmpipe generates mips by drawing with a blit program that
// it compiles for each texture format at its first use, 40-110 ms apiece, and a cold
// start met five formats (the material textures, the slopes, the masks, the sky cube,
// the cloud shadows): about 0.25 s of JIT for work that takes a few ms here. The chain
// is also the same on every driver, where a blit's filtering is the driver's choice.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image_io.h"

namespace terra {

// The next level down: max(1, floor(size / 2)) on each axis, as GL sizes its chain. Each
// texel is the mean of the area of img it covers: 2x2 texels where the size is even; on
// an odd axis (n = 2m + 1 texels onto m) a span of (2m + 1) / m texels, its end texels
// weighted by their overlap, so no texel of img is dropped and none counts twice.
Image halveImage(const Image& img);
// The same of a width x height image of channels floats a texel at pixels.
Image halveImage(const float* pixels, int width, int height, int channels);

// The levels below a width x height image of channels floats a texel at pixels, which
// is not copied: levels 1, 2, ... down to 1x1 (none for a 1x1 image).
std::vector<Image> mipLevelsBelow(const float* pixels, int width, int height, int channels);

// One level of an 8-bit sRGB chain: RGBA, alpha 255, rows as in Image.
struct Srgb8Level {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// The mip chain of an sRGB-encoded image (values in [0, 1]; one channel is spread to
// RGB, a fourth is ignored) as 8-bit sRGB levels. Level 0 holds the image's own values
// rounded to 8 bits; each level below is averaged in linear light and encoded again, as
// GL asks of an sRGB texture's mips, so a fine 0/1 checker fades to sRGB 188, the encoded
// 0.5, not to 128.
std::vector<Srgb8Level> srgb8MipChain(const Image& encoded);

}  // namespace terra
