// Image I/O through OpenImageIO. Reads any format OIIO knows as float; writes PNG
// (8-bit, already display-encoded) and EXR (linear float or half), always atomically:
// the pixels go to a temporary file in the destination folder, which is renamed over
// the destination only once it is complete.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace terra {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;  // row-major, row 0 at the top, interleaved channels

  float& at(int x, int y, int c) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// A width x height image of the given channels, every sample fill.
inline Image makeImage(int width, int height, int channels, float fill = 0.0f) {
  return Image{width, height, channels,
               std::vector<float>(size_t(width) * size_t(height) * size_t(channels), fill)};
}

// What a file holds before conversion to float: needed to tell a 16-bit heightmap
// (value/65535) from a float one (raw value).
struct ImageFileInfo {
  int width = 0, height = 0, channels = 0;
  bool isFloat = false;  // half or float samples
  int bitsPerSample = 0;
  std::string formatName;  // "png", "openexr", ...
};

// Throws InputError naming the path on a missing, unreadable or zero-size image.
Image readImage(const std::string& path, ImageFileInfo* info = nullptr);

struct ImageMetadata {
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, std::vector<float>>> floats;  // stored as float arrays
  bool hasWorldToCamera = false;
  std::array<float, 16> worldToCamera{};  // row-major, as OpenEXR's M44f
};

enum class ExrPixelType { Half, Float };

// Writes an 8-bit PNG from values in [0,1] (clamped, rounded). Throws InputError on an
// unwritable path, InternalError on an encoder failure; the destination is untouched.
void writePng8(const std::string& path, const Image& display);
// 16-bit PNG from values in [0,1]: heightmaps.
void writePng16(const std::string& path, const Image& values);
// channelNames, when given, names every channel (compositors read "Z", "N.x", "albedo.R"
// ...); else OpenImageIO's R, G, B, A.
void writeExr(const std::string& path, const Image& linear, const ImageMetadata& meta,
              ExrPixelType type = ExrPixelType::Float,
              const std::vector<std::string>& channelNames = {});

// Throws InputError naming path and the first texel (x,y and channel) that is NaN or
// infinite; noun names what the image is ("sky texel", "texture texel").
void checkFiniteImage(const Image& img, const std::string& path, const std::string& noun);

// Levels of a full mip chain for an image size pixels on its longer side: down to 1x1.
inline int mipLevelCount(int size) {
  int n = 1;
  while ((size >> n) > 0) ++n;
  return n;
}

// "png", "exr" or "" from a path's extension, lower case.
std::string imageExtension(const std::string& path);

}  // namespace terra
