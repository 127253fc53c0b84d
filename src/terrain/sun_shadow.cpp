#include "terrain/sun_shadow.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel.h"

namespace terra {

namespace {
constexpr float kNeverLit = 3e38f;
}  // namespace

SunShadowMap bakeSunShadowMap(const Heightfield& hf, const TerrainFrame& frame,
                              const glm::dvec3& toSun) {
  SunShadowMap map;
  map.width = hf.width;
  map.height = hf.height;
  map.values = hf.values;
  const double horizontal = std::hypot(toSun.x, toSun.z);
  if (horizontal < 1e-9) {
    // Overhead, every point over the map sees the sun; underneath, none does.
    if (toSun.y < 0.0) std::fill(map.values.begin(), map.values.end(), kNeverLit);
    return map;
  }
  if (!(frame.heightScale > 0.0)) return map;  // a flat map shades nothing

  // The sweep's major axis is the one the sun's line crosses most samples of per metre.
  const bool majorIsX =
      std::abs(toSun.x) / frame.cellMetres.x >= std::abs(toSun.z) / frame.cellMetres.y;
  const int majorCount = majorIsX ? hf.width : hf.height;
  const int minorCount = majorIsX ? hf.height : hf.width;
  const double towardsMajor = majorIsX ? toSun.x : toSun.z;
  const double towardsMinor = majorIsX ? toSun.z : toSun.x;
  const double majorCell = majorIsX ? frame.cellMetres.x : frame.cellMetres.y;
  const double minorCell = majorIsX ? frame.cellMetres.y : frame.cellMetres.x;
  // One sample along the major axis towards the sun moves minorStep samples along the
  // other axis, and the sun's line rises by drop (in units of v) over it.
  const double minorStep = (towardsMinor / minorCell) / (std::abs(towardsMajor) / majorCell);
  const double drop = majorCell * toSun.y / std::abs(towardsMajor) / frame.heightScale;
  // The major axis crosses at least as many samples as the other, so |minorStep| <= 1;
  // a frame at the ends of double (cells of 1e-300 and 1e300 m) can make either
  // meaningless, and then the map shades nothing rather than something wrong.
  if (!(std::abs(minorStep) <= 1.0) || std::isnan(drop)) return map;
  const int majorDir = towardsMajor > 0.0 ? 1 : -1;
  auto index = [&](int major, int minor) {
    return majorIsX ? size_t(minor) * hf.width + major : size_t(major) * hf.width + minor;
  };
  // Lines parallel to the sun, kLinesPerSample per sample across it, are walked away from
  // the sun one column at a time, each keeping its own running maximum: carried along
  // its own line, L is not blurred by an interpolation at every column. Line c crosses
  // column k (k = 0 on the sun's side) at minor position cFirst + c / kLinesPerSample -
  // k * minorStep; a sample takes the two lines either side of it, interpolated once.
  // Lines are independent, so blocks of them are walked in parallel; a block also walks
  // the first line of the next, which its last samples interpolate towards.
  constexpr int kLinesPerSample = 4;
  const double span = double(majorCount - 1) * minorStep;
  const double cFirst = std::min(0.0, span);
  const double cLast = double(minorCount - 1) + std::max(0.0, span);
  const int lineCount = int(std::ceil((cLast - cFirst) * kLinesPerSample)) + 2;
  const int blockCount = std::max(1, std::min(8, lineCount / 256));
  // The heights column by column (k = 0 on the sun's side), contiguous whichever axis is
  // major.
  std::vector<float> columns(size_t(majorCount) * minorCount);
  const int first = majorDir > 0 ? majorCount - 1 : 0;
  for (int k = 0; k < majorCount; ++k)
    for (int minor = 0; minor < minorCount; ++minor)
      columns[size_t(k) * minorCount + minor] = hf.values[index(first - k * majorDir, minor)];
  constexpr float kBeyond = -3e38f;  // a line outside the map carries no shadow
  parallelRows(blockCount, [&](int block) {
    const int lineBegin = int(int64_t(lineCount - 1) * block / blockCount);
    const int lineEnd =
        int(int64_t(lineCount - 1) * (block + 1) / blockCount);  // owned: [begin, end)
    std::vector<float> running(size_t(lineEnd - lineBegin + 1), kBeyond);
    for (int k = 0; k < majorCount; ++k) {
      const int major = first - k * majorDir;
      const double shift = double(k) * minorStep;
      const float* column = &columns[size_t(k) * minorCount];
      // Each line's surface height where it crosses this column (the bilinear surface is
      // linear along a column), then its running maximum less the drop of one column.
      for (int line = lineBegin; line <= lineEnd; ++line) {
        const double at = cFirst + double(line) / kLinesPerSample - shift;
        float& r = running[size_t(line - lineBegin)];
        if (at < 0.0 || at > double(minorCount - 1)) {
          r = kBeyond;
          continue;
        }
        const int i0 = std::min(int(at), std::max(minorCount - 2, 0));
        const int i1 = std::min(i0 + 1, minorCount - 1);
        const float f = float(at - i0);
        const float h = column[i0] + (column[i1] - column[i0]) * f;
        r = std::max(h, r - float(drop));
      }
      if (k == 0) continue;  // the first column sees the sun past nothing but itself
      // The samples whose lower line this block owns.
      const double toLine = kLinesPerSample;
      const int minorBegin =
          std::max(0, int(std::ceil((lineBegin) / toLine + cFirst - shift - 1e-9)));
      const int minorEnd =
          std::min(minorCount, int(std::ceil(lineEnd / toLine + cFirst - shift - 1e-9)));
      for (int minor = minorBegin; minor < minorEnd; ++minor) {
        const double c = (double(minor) + shift - cFirst) * toLine;
        const int l0 = std::clamp(int(c), lineBegin, lineEnd - 1);
        const float f = float(std::clamp(c - l0, 0.0, 1.0));
        const float a = running[size_t(l0 - lineBegin)], b = running[size_t(l0 + 1 - lineBegin)];
        // A line beyond the map on one side: the other alone.
        const float carried = a <= kBeyond ? b : b <= kBeyond ? a : a + (b - a) * f;
        float& l = map.values[index(major, minor)];
        l = std::min(std::max(l, carried), kNeverLit);
      }
    }
  });
  return map;
}

double sunShadowHeight(const SunShadowMap& map, const TerrainFrame& frame, double x, double z) {
  const double gx =
      std::clamp((x - frame.minCorner.x) / frame.cellMetres.x, 0.0, double(map.width - 1));
  const double gz =
      std::clamp((z - frame.minCorner.y) / frame.cellMetres.y, 0.0, double(map.height - 1));
  const int x0 = std::min(int(gx), map.width - 2), z0 = std::min(int(gz), map.height - 2);
  const double fx = gx - x0, fz = gz - z0;
  auto at = [&](int i, int j) { return double(map.values[size_t(j) * map.width + i]); };
  const double v = (at(x0, z0) * (1.0 - fx) + at(x0 + 1, z0) * fx) * (1.0 - fz) +
                   (at(x0, z0 + 1) * (1.0 - fx) + at(x0 + 1, z0 + 1) * fx) * fz;
  return frame.worldHeight(float(v));
}

}  // namespace terra
