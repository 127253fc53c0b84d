#include "terrain/heightfield.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "core/hash.h"
#include "core/image_io.h"
#include "core/input_file.h"
#include "terrain/dem.h"
#include "terrain/surface.h"

namespace terra {

void Heightfield::rehash() {
  int dims[2] = {width, height};
  uint64_t h = fnv1a64(dims, sizeof dims);
  contentHash = fnv1a64(values.data(), values.size() * sizeof(float), h);
}

bool isRawHeightmap(const std::string& path) {
  const std::string ext = imageExtension(path);
  return ext == "r16" || ext == "r32" || ext == "raw";
}

namespace {

// A width x height map from path whose sample i is sampleAt(i), every one checked finite.
template <typename SampleAt>
Heightfield heightfieldFrom(const std::string& path, int width, int height, SampleAt sampleAt) {
  Heightfield hf;
  hf.width = width;
  hf.height = height;
  hf.source = path;
  hf.values.resize(size_t(width) * height);
  for (size_t i = 0; i < hf.values.size(); ++i) {
    const float v = sampleAt(i);
    if (!std::isfinite(v))
      throw InputError(path, "heightmap sample " + std::to_string(i % hf.width) + "," +
                                 std::to_string(i / hf.width) + " is not a finite number");
    hf.values[i] = v;
  }
  hf.rehash();
  return hf;
}

Heightfield loadRawHeightfield(const std::string& path, const RawLayout& raw) {
  checkInputFile(path, "heightmap", kMaxImageFileBytes);
  const bool isFloat = imageExtension(path) == "r32";
  const uintmax_t sampleBytes = isFloat ? 4 : 2;
  const uintmax_t bytes = std::filesystem::file_size(path);
  const char* kind = isFloat ? "32-bit float" : "16-bit";
  if (bytes % sampleBytes != 0)
    throw InputError(
        path, std::to_string(bytes) + " bytes is not a whole number of " + kind + " samples");
  const uintmax_t samples = bytes / sampleBytes;
  glm::ivec2 size = raw.size;
  if (size == glm::ivec2(0)) {
    const auto side = uintmax_t(std::llround(std::sqrt(double(samples))));
    if (side * side != samples || side < 2)
      throw InputError(path,
                       std::to_string(samples) + " " + kind +
                           " samples make no square map: give terrain.raw_size [width, height]");
    size = glm::ivec2(int(side));
  } else if (uintmax_t(size.x) * uintmax_t(size.y) != samples) {
    throw InputError(path,
                     "terrain.raw_size " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                         " needs " + std::to_string(uintmax_t(size.x) * size.y * sampleBytes) +
                         " bytes of " + kind + " samples; the file has " + std::to_string(bytes));
  }
  std::vector<unsigned char> data(bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(data.data()), std::streamsize(bytes)))
    throw InputError(path, "cannot read the heightmap");
  const bool swap = (raw.byteOrder == ByteOrder::Big) != (std::endian::native == std::endian::big);
  return heightfieldFrom(path, size.x, size.y, [&](size_t i) {
    unsigned char* b = data.data() + i * sampleBytes;
    if (swap) std::reverse(b, b + sampleBytes);
    if (isFloat) {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    uint16_t u;
    std::memcpy(&u, b, 2);
    return float(u) / 65535.0f;
  });
}

}  // namespace

Heightfield loadHeightfield(const std::string& path, const RawLayout& raw) {
  if (isRawHeightmap(path)) return loadRawHeightfield(path, raw);
  if (isDemFile(path)) return loadDem(path);
  ImageFileInfo info;
  Image img = readImage(path, &info);
  if (img.width < 2 || img.height < 2)
    throw InputError(path, "heightmap must be at least 2x2 samples, got " +
                               std::to_string(img.width) + "x" + std::to_string(img.height));
  return heightfieldFrom(path, img.width, img.height,
                         [&](size_t i) { return img.pixels[i * img.channels]; });
}

Heightfield resampleToFit(const Heightfield& hf, int maxSamples) {
  if (hf.width <= maxSamples && hf.height <= maxSamples) return hf;
  const double scale =
      double(maxSamples - 1) / double(std::max(hf.width, hf.height) - 1);  // new per old spacing
  return resampleHeightfield(hf, std::max(2, int(std::floor((hf.width - 1) * scale)) + 1),
                             std::max(2, int(std::floor((hf.height - 1) * scale)) + 1));
}

namespace {

// A width x height map of hf's kind: its source, units, spacing and no-data count, with
// room for its samples.
Heightfield sameKind(const Heightfield& hf, int width, int height) {
  Heightfield out;
  out.width = width;
  out.height = height;
  out.source = hf.source;
  out.heightsInMetres = hf.heightsInMetres;
  out.spacingMetres = hf.spacingMetres;
  out.noDataFilled = hf.noDataFilled;
  out.values.resize(size_t(width) * height);
  return out;
}

}  // namespace

Heightfield resampleHeightfield(const Heightfield& hf, int width, int height) {
  TM_CHECK(width >= 2 && height >= 2);
  Heightfield out = sameKind(hf, width, height);
  out.spacingMetres *= glm::dvec2(hf.width - 1, hf.height - 1) / glm::dvec2(width - 1, height - 1);
  for (int z = 0; z < out.height; ++z)
    for (int x = 0; x < out.width; ++x) {
      // Old-grid coordinates of the new sample: the ends map onto the ends.
      const double u = double(x) * (hf.width - 1) / double(out.width - 1);
      const double v = double(z) * (hf.height - 1) / double(out.height - 1);
      const int i = std::min(int(u), hf.width - 2), j = std::min(int(v), hf.height - 2);
      const double fu = u - i, fv = v - j;
      const double h = (1 - fu) * (1 - fv) * hf.at(i, j) + fu * (1 - fv) * hf.at(i + 1, j) +
                       (1 - fu) * fv * hf.at(i, j + 1) + fu * fv * hf.at(i + 1, j + 1);
      out.values[size_t(z) * out.width + x] = float(h);
    }
  out.rehash();
  return out;
}

Heightfield cropHeightfield(const Heightfield& hf, int x0, int z0, int width, int height) {
  TM_CHECK(width >= 2 && height >= 2 && x0 >= 0 && z0 >= 0 && x0 + width <= hf.width &&
           z0 + height <= hf.height);
  Heightfield out = sameKind(hf, width, height);
  for (int z = 0; z < height; ++z)
    std::copy_n(hf.values.begin() + ptrdiff_t(size_t(z0 + z) * hf.width + x0), width,
                out.values.begin() + ptrdiff_t(size_t(z) * width));
  out.rehash();
  return out;
}

Heightfield makeFlatHeightfield(int width, int height, float value) {
  TM_CHECK(width >= 2 && height >= 2);
  Heightfield hf;
  hf.width = width;
  hf.height = height;
  hf.values.assign(size_t(width) * height, value);
  hf.source = "flat";
  hf.rehash();
  return hf;
}

TerrainFrame TerrainFrame::from(const TerrainDesc& desc, const Heightfield& hf) {
  TerrainFrame f;
  // A georeferenced DEM brings its own extent and metres, unless the scene gives them.
  const glm::dvec2 cells(hf.width - 1, hf.height - 1);
  const bool ownSize = !desc.sizeGiven && hf.spacingMetres.x > 0.0 && hf.spacingMetres.y > 0.0;
  const glm::dvec2 size = ownSize ? hf.spacingMetres * cells : desc.sizeMetres;
  const bool ownRange = !desc.heightRangeGiven && hf.heightsInMetres;
  const glm::dvec2 range = ownRange ? glm::dvec2(0.0, 1.0) : desc.heightRangeMetres;
  f.minCorner = desc.centreMetres - 0.5 * size;
  f.cellMetres = size / cells;
  f.lo = range.x;
  f.heightScale = range.y - range.x;
  auto [mn, mx] = std::minmax_element(hf.values.begin(), hf.values.end());
  double y0 = f.worldHeight(*mn), y1 = f.worldHeight(*mx);
  // Pad the box vertically: a ray leaving through the bottom face must be seen at or
  // under the surface there, even where rounding puts the computed exit point a hair
  // above it (a flat map's box has zero height). The box is only a bound, so a pad
  // costs nothing in accuracy.
  const double pad = 1e-3 + 1e-5 * std::max(std::abs(y0), std::abs(y1));
  f.boxMin = {f.minCorner.x, std::min(y0, y1) - pad, f.minCorner.y};
  f.boxMax = {f.minCorner.x + size.x, std::max(y0, y1) + pad, f.minCorner.y + size.y};
  f.edge = desc.edge;
  return f;
}

double gridHeight(const Heightfield& hf, double gx, double gz) {
  gx = std::clamp(gx, 0.0, double(hf.cellsX()));
  gz = std::clamp(gz, 0.0, double(hf.cellsZ()));
  const int cx = std::min(int(gx), hf.cellsX() - 1), cz = std::min(int(gz), hf.cellsZ() - 1);
  const glm::dvec4 h(hf.at(cx, cz), hf.at(cx + 1, cz), hf.at(cx, cz + 1), hf.at(cx + 1, cz + 1));
  return surface::patchHeight(h, glm::dvec2(gx - cx, gz - cz));
}

double surfaceHeight(const Heightfield& hf, const TerrainFrame& frame, double x, double z) {
  double gx = std::clamp((x - frame.minCorner.x) / frame.cellMetres.x, 0.0, double(hf.cellsX()));
  double gz = std::clamp((z - frame.minCorner.y) / frame.cellMetres.y, 0.0, double(hf.cellsZ()));
  int cx = std::min(int(gx), hf.cellsX() - 1);
  int cz = std::min(int(gz), hf.cellsZ() - 1);
  glm::dvec4 h(frame.worldHeight(hf.at(cx, cz)), frame.worldHeight(hf.at(cx + 1, cz)),
               frame.worldHeight(hf.at(cx, cz + 1)), frame.worldHeight(hf.at(cx + 1, cz + 1)));
  return surface::patchHeight(h, glm::dvec2(gx - cx, gz - cz));
}

std::vector<glm::vec2> sampleSlopes(const Heightfield& hf, const TerrainFrame& frame) {
  std::vector<glm::vec2> slopes(size_t(hf.width) * hf.height);
  const double scaleX = frame.heightScale / frame.cellMetres.x;
  const double scaleZ = frame.heightScale / frame.cellMetres.y;
  for (int z = 0; z < hf.height; ++z) {
    const int z0 = std::max(z - 1, 0), z1 = std::min(z + 1, hf.height - 1);
    for (int x = 0; x < hf.width; ++x) {
      const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, hf.width - 1);
      const double dx = (double(hf.at(x1, z)) - hf.at(x0, z)) / (x1 - x0) * scaleX;
      const double dz = (double(hf.at(x, z1)) - hf.at(x, z0)) / (z1 - z0) * scaleZ;
      slopes[size_t(z) * hf.width + x] =
          glm::vec2(float(std::clamp(dx, -double(kMaxShadingSlope), double(kMaxShadingSlope))),
                    float(std::clamp(dz, -double(kMaxShadingSlope), double(kMaxShadingSlope))));
    }
  }
  return slopes;
}

}  // namespace terra
