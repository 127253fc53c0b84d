#include "terrain/dem.h"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/image_io.h"
#include "core/input_file.h"

namespace terra {

namespace {

// GDAL's drivers, once per process; its messages are collected, not printed.
void initGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

Dataset openDataset(const std::string& path) {
  initGdal();
  CPLErrorReset();
  return Dataset(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
}

std::string gdalMessage() {
  const std::string m = CPLGetLastErrorMsg();
  return m.empty() ? "GDAL cannot read it" : shortenForMessage(m, 200);
}

bool georeferenced(GDALDataset& d) {
  double gt[6];
  return d.GetGeoTransform(gt) == CE_None && d.GetSpatialRef() != nullptr;
}

// Metres per unit of the band's values, from its unit type (GDAL names feet variously).
double verticalMetresPerUnit(GDALRasterBand& band) {
  const std::string unit = band.GetUnitType();
  if (unit == "ft" || unit == "foot" || unit == "feet") return 0.3048;
  if (unit == "US survey foot" || unit == "ft-us") return 1200.0 / 3937.0;
  return 1.0;
}

// The grid spacing in metres along x (columns) and z (rows), or 0 without a geotransform.
glm::dvec2 spacingMetres(GDALDataset& d, const std::string& path) {
  double gt[6];
  if (d.GetGeoTransform(gt) != CE_None) return glm::dvec2(0.0);
  if (gt[2] != 0.0 || gt[4] != 0.0)
    throw InputError(path,
                     "the DEM's grid is rotated against its reference system; "
                     "warp it north-up first (gdalwarp)");
  glm::dvec2 spacing(std::abs(gt[1]), std::abs(gt[5]));
  const OGRSpatialReference* srs = d.GetSpatialRef();
  if (srs && srs->IsGeographic()) {
    // Degrees: the lengths of a degree along the meridian and along the parallel at the
    // map's middle latitude, from the radii of curvature of the reference system's own
    // ellipsoid (WGS 84: 111.13 km and 78.85 km at 45 degrees, 111.41 km and 55.80 km at 60).
    const double latitude = gt[3] + gt[5] * 0.5 * d.GetRasterYSize();
    const double rad = glm::radians(latitude);
    const double a = srs->GetSemiMajor();
    const double inverseFlattening = srs->GetInvFlattening();
    const double f = inverseFlattening > 0.0 ? 1.0 / inverseFlattening : 0.0;  // 0: a sphere
    const double e2 = f * (2.0 - f);
    const double w = std::sqrt(1.0 - e2 * std::sin(rad) * std::sin(rad));
    const double meridianRadius = a * (1.0 - e2) / (w * w * w);
    const double primeVerticalRadius = a / w;
    spacing *= glm::dvec2(primeVerticalRadius * std::cos(rad), meridianRadius) * glm::radians(1.0);
  } else if (srs && srs->IsProjected()) {
    spacing *= srs->GetLinearUnits();
  }
  return spacing;
}

}  // namespace

bool isDemFile(const std::string& path) {
  static const char* kDemExtensions[] = {"dem", "hgt", "asc", "bil", "bt", "dt0",
                                         "dt1", "dt2", "grd", "img", "vrt"};
  const std::string ext = imageExtension(path);
  for (const char* e : kDemExtensions)
    if (ext == e) return true;
  if (ext != "tif" && ext != "tiff") return false;
  Dataset d = openDataset(path);
  return d && georeferenced(*d);
}

Heightfield loadDem(const std::string& path) {
  checkInputFile(path, "heightmap", kMaxImageFileBytes);
  Dataset d = openDataset(path);
  if (!d) throw InputError(path, "cannot read the DEM: " + gdalMessage());
  const int width = d->GetRasterXSize(), height = d->GetRasterYSize();
  if (d->GetRasterCount() < 1 || width < 2 || height < 2)
    throw InputError(path, "a DEM needs one band of at least 2x2 samples, got " +
                               std::to_string(width) + "x" + std::to_string(height));
  if (uintmax_t(width) * uintmax_t(height) >
      uintmax_t(kMaxHeightmapSamples) * kMaxHeightmapSamples * 4)
    throw InputError(path, "a DEM of " + std::to_string(width) + "x" + std::to_string(height) +
                               " samples is too large to read");
  GDALRasterBand* band = d->GetRasterBand(1);
  std::vector<float> values(size_t(width) * height);
  if (band->RasterIO(GF_Read, 0, 0, width, height, values.data(), width, height, GDT_Float32, 0,
                     0) != CE_None)
    throw InputError(path, "cannot read the DEM's samples: " + gdalMessage());

  // No-data and NaN samples are filled from the valid ones around them.
  int hasNoData = 0;
  const double noData = band->GetNoDataValue(&hasNoData);
  const float hole = hasNoData ? float(noData) : -3.0e38f;
  long holes = 0;
  for (float& v : values)
    if (!std::isfinite(v) || (hasNoData && v == float(noData))) v = hole, ++holes;
  if (holes == long(values.size())) throw InputError(path, "the DEM has no valid sample");
  if (holes > 0) {
    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    Dataset scratch(mem->Create("", width, height, 1, GDT_Float32, nullptr));
    GDALRasterBand* b = scratch->GetRasterBand(1);
    b->SetNoDataValue(hole);
    if (b->RasterIO(GF_Write, 0, 0, width, height, values.data(), width, height, GDT_Float32, 0,
                    0) != CE_None ||
        GDALFillNodata(b, nullptr, double(std::max(width, height)), 0, 0, nullptr, nullptr,
                       nullptr) != CE_None ||
        b->RasterIO(GF_Read, 0, 0, width, height, values.data(), width, height, GDT_Float32, 0,
                    0) != CE_None)
      throw InputError(path, "cannot fill the DEM's no-data samples: " + gdalMessage());
    std::fprintf(stderr,
                 "terramarch: warning: %s: %ld no-data samples filled from their neighbours\n",
                 shortenForMessage(path).c_str(), holes);
  }

  const double metresPerUnit = verticalMetresPerUnit(*band);
  Heightfield hf;
  hf.width = width;
  hf.height = height;
  hf.source = path;
  hf.values.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = double(values[i]) * metresPerUnit;
    if (!std::isfinite(v) || v == double(hole) * metresPerUnit)
      throw InputError(path, "DEM sample " + std::to_string(i % size_t(width)) + "," +
                                 std::to_string(i / size_t(width)) + " could not be filled");
    hf.values[i] = float(v);
  }
  hf.heightsInMetres = true;
  hf.spacingMetres = spacingMetres(*d, path);
  hf.noDataFilled = holes;
  hf.rehash();
  return hf;
}

}  // namespace terra
