// DEMs through GDAL (terrain/dem.h): heights in metres and the grid spacing from the
// georeferencing, projected or geographic; no-data filled; bad files named; a real DEM
// of Luxembourg (committed, tests/data/dem/SOURCE.md) against its publisher's known
// answers; the real USGS DEM of St Helens (shared asset) at its true scale.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "core/error.h"
#include "terrain/dem.h"
#include "test_util.h"

using namespace terra;

namespace {

// An ESRI ASCII grid: 5 columns, 4 rows, row 0 the northern one.
std::string asciiGrid(double cellSize, double xll, double yll, const std::string& rows) {
  return "ncols 5\nnrows 4\nxllcorner " + std::to_string(xll) + "\nyllcorner " +
         std::to_string(yll) + "\ncellsize " + std::to_string(cellSize) + "\nNODATA_value -9999\n" +
         rows;
}

const char* kRows =
    "10 11 12 13 14\n"
    "20 21 -9999 23 24\n"
    "30 31 32 33 34\n"
    "40 41 42 43 44\n";

// The length of a degree on WGS 84 at a latitude, by the usual Fourier series (accurate
// to about a centimetre): the test's own form, not the radii of curvature dem.cpp uses.
double metresPerDegreeOfLatitude(double latitudeDegrees) {
  const double p = glm::radians(latitudeDegrees);
  return 111132.954 - 559.822 * std::cos(2.0 * p) + 1.175 * std::cos(4.0 * p);
}
double metresPerDegreeOfLongitude(double latitudeDegrees) {
  const double p = glm::radians(latitudeDegrees);
  return 111412.84 * std::cos(p) - 93.5 * std::cos(3.0 * p) + 0.118 * std::cos(5.0 * p);
}

}  // namespace

TEST(Dem, AsciiGridLoadsInMetresWithItsSpacingAndNoDataFilled) {
  test::TempDir dir;
  const std::string path = dir.file("grid.asc");
  std::ofstream(path) << asciiGrid(30.0, 1000.0, 2000.0, kRows);
  ASSERT_TRUE(isDemFile(path));
  const Heightfield hf = loadHeightfield(path);
  ASSERT_EQ(hf.width, 5);
  ASSERT_EQ(hf.height, 4);
  EXPECT_TRUE(hf.heightsInMetres);
  EXPECT_EQ(hf.spacingMetres, glm::dvec2(30.0, 30.0));
  EXPECT_FLOAT_EQ(hf.at(0, 0), 10.0f);  // the north-west corner
  EXPECT_FLOAT_EQ(hf.at(4, 3), 44.0f);
  EXPECT_EQ(hf.noDataFilled, 1);  // reported in --stats as heightmap_no_data_filled
  // The hole is filled from its neighbours (12 and 32 above and below, 21 and 23 beside).
  EXPECT_GT(hf.at(2, 1), 15.0f);
  EXPECT_LT(hf.at(2, 1), 29.0f);

  // A scene that gives neither size nor height range gets the DEM's: 30 m cells, metres.
  TerrainDesc desc;
  TerrainFrame f = TerrainFrame::from(desc, hf);
  EXPECT_EQ(f.cellMetres, glm::dvec2(30.0, 30.0));
  EXPECT_DOUBLE_EQ(f.worldHeight(hf.at(1, 1)), 21.0);
  EXPECT_DOUBLE_EQ(f.boxMax.x - f.boxMin.x, 120.0);
  // One that gives them keeps them.
  desc.sizeGiven = desc.heightRangeGiven = true;
  desc.sizeMetres = {400.0, 300.0};
  desc.heightRangeMetres = {5.0, 7.0};
  f = TerrainFrame::from(desc, hf);
  EXPECT_EQ(f.cellMetres, glm::dvec2(100.0, 100.0));
  EXPECT_DOUBLE_EQ(f.worldHeight(1.0f), 7.0);
}

TEST(Dem, GeographicGridsAreScaledByTheLengthOfADegree) {
  test::TempDir dir;
  const std::string path = dir.file("geo.asc");
  std::ofstream(path) << asciiGrid(0.001, 10.0, 59.998, kRows);
  std::ofstream(dir.file("geo.prj"))
      << R"(GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137,298.257223563]],)"
         R"(PRIMEM["Greenwich",0],UNIT["Degree",0.017453292519943295]])";
  const Heightfield hf = loadHeightfield(path);
  // At latitude 60 (the grid's middle row) a degree is 111412 m along the meridian and
  // 55800 m along the parallel on WGS 84 (the textbook series below, an independent form).
  EXPECT_NEAR(hf.spacingMetres.x, 0.001 * metresPerDegreeOfLongitude(60.0), 0.002);
  EXPECT_NEAR(hf.spacingMetres.y, 0.001 * metresPerDegreeOfLatitude(60.0), 0.002);
  EXPECT_NEAR(hf.spacingMetres.x, 55.800, 0.005);
  EXPECT_NEAR(hf.spacingMetres.y, 111.412, 0.005);
}

TEST(Dem, AGeoTiffInUtmHasItsPixelSpacingInMetres) {
  // A GeoTIFF as GIS tools write it: UTM zone 10N (EPSG:32610), 25 m pixels, Float32
  // elevations with a no-data value. The metres come from the geotransform.
  test::TempDir dir;
  const std::string path = dir.file("utm.tif");
  GDALAllRegister();
  {
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
    ASSERT_NE(driver, nullptr);
    GDALDataset* ds = driver->Create(path.c_str(), 9, 7, 1, GDT_Float32, nullptr);
    ASSERT_NE(ds, nullptr);
    double transform[6] = {560000.0, 25.0, 0.0, 5120000.0, 0.0, -25.0};
    ds->SetGeoTransform(transform);
    OGRSpatialReference srs;
    srs.importFromEPSG(32610);
    ds->SetSpatialRef(&srs);
    std::vector<float> heights(9 * 7);
    for (int i = 0; i < 9 * 7; ++i) heights[size_t(i)] = 1200.0f + 3.0f * float(i);
    heights[20] = -32768.0f;
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(-32768.0);
    ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, 9, 7, heights.data(), 9, 7, GDT_Float32, 0, 0),
              CE_None);
    GDALClose(ds);
  }
  ASSERT_TRUE(isDemFile(path));
  const Heightfield hf = loadHeightfield(path);
  ASSERT_EQ(hf.width, 9);
  ASSERT_EQ(hf.height, 7);
  EXPECT_TRUE(hf.heightsInMetres);
  EXPECT_EQ(hf.spacingMetres, glm::dvec2(25.0, 25.0));
  EXPECT_FLOAT_EQ(hf.at(0, 0), 1200.0f);
  EXPECT_FLOAT_EQ(hf.at(8, 6), 1200.0f + 3.0f * 62.0f);
  EXPECT_EQ(hf.noDataFilled, 1);
  EXPECT_GT(hf.at(2, 2), 1200.0f);  // filled from its neighbours, not left at -32768
  // Resampled or cropped (convert, a map too large for a texture), it is still the map
  // whose hole was filled, in metres.
  for (const Heightfield& part : {resampleHeightfield(hf, 5, 4), cropHeightfield(hf, 1, 1, 3, 3)}) {
    EXPECT_EQ(part.noDataFilled, 1);
    EXPECT_TRUE(part.heightsInMetres);
  }
  // Without size or height_range the scene takes the map as it is: 200 x 150 m.
  const TerrainFrame f = TerrainFrame::from(TerrainDesc{}, hf);
  EXPECT_DOUBLE_EQ(f.cellMetres.x * hf.cellsX(), 200.0);
  EXPECT_DOUBLE_EQ(f.cellMetres.y * hf.cellsZ(), 150.0);
}

TEST(Dem, BadDemsAreNamed) {
  test::TempDir dir;
  auto expectError = [](const std::string& path, const std::string& needle) {
    try {
      loadHeightfield(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  std::ofstream(dir.file("garbage.dem")) << "not a DEM at all";
  expectError(dir.file("garbage.dem"), "cannot read the DEM");
  std::ofstream(dir.file("holes.asc"))
      << asciiGrid(30.0, 0.0, 0.0,
                   "-9999 -9999 -9999 -9999 -9999\n-9999 -9999 -9999 -9999 -9999\n"
                   "-9999 -9999 -9999 -9999 -9999\n-9999 -9999 -9999 -9999 -9999\n");
  expectError(dir.file("holes.asc"), "no valid sample");
  expectError(dir.file("missing.hgt"), "no such heightmap");
}

TEST(Dem, TheUsgsDemOfStHelensLoadsAtItsTrueScale) {
  const std::string rel = "terrain/mt_st_helens/SainteHelens.dem";
  if (!test::haveSharedAsset(rel)) GTEST_SKIP() << "shared asset " << rel << " is absent";
  const Heightfield hf = loadHeightfield(test::sharedAsset(rel));
  EXPECT_TRUE(hf.heightsInMetres);
  // Level 1, 30 m x 30 m x 1 m, elevations 682 ... 2543 m (its header).
  EXPECT_NEAR(hf.spacingMetres.x, 30.0, 0.5);
  EXPECT_NEAR(hf.spacingMetres.y, 30.0, 0.5);
  float lo = 1e9f, hi = -1e9f;
  for (float v : hf.values) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_NEAR(lo, 682.0, 1.0);
  EXPECT_NEAR(hi, 2543.0, 1.0);
  std::printf("St Helens DEM: %dx%d samples, %.2f x %.2f m, %.0f ... %.0f m\n", hf.width, hf.height,
              hf.spacingMetres.x, hf.spacingMetres.y, lo, hi);
}

TEST(Dem, AnSrtmTileIsPlacedByItsNameInArcSecondsAtItsLatitude) {
  // SRTM 3 arc-second tiles carry no header: GDAL places N46E007.hgt by its name (46 to
  // 47 N, 7 to 8 E; 1201 x 1201 big-endian int16, -32768 no-data).
  test::TempDir dir;
  const std::string path = dir.file("N46E007.hgt");
  {
    std::ofstream out(path, std::ios::binary);
    for (int z = 0; z < 1201; ++z)
      for (int x = 0; x < 1201; ++x) {
        const int v = (x == 600 && z == 300) ? -32768 : 1000 + x + z;
        const char b[2] = {char((v >> 8) & 0xff), char(v & 0xff)};
        out.write(b, 2);
      }
  }
  ASSERT_TRUE(isDemFile(path));
  const Heightfield hf = loadHeightfield(path);
  ASSERT_EQ(hf.width, 1201);
  ASSERT_EQ(hf.height, 1201);
  EXPECT_EQ(hf.noDataFilled, 1);
  EXPECT_FLOAT_EQ(hf.at(0, 0), 1000.0f);  // the north-west corner, 47 N 7 E
  EXPECT_FLOAT_EQ(hf.at(1200, 1200), 3400.0f);
  EXPECT_NEAR(hf.at(600, 300), 1900.0f, 2.0f);  // filled from a plane's neighbours
  // Its middle row is 46.5 N: 3 arc-seconds are 63.97 m east-west, 92.63 m north-south.
  EXPECT_NEAR(hf.spacingMetres.x, metresPerDegreeOfLongitude(46.5) / 1200.0, 1e-3);
  EXPECT_NEAR(hf.spacingMetres.y, metresPerDegreeOfLatitude(46.5) / 1200.0, 1e-3);
}

TEST(Dem, TheCommittedDemOfLuxembourgMatchesItsPublishersKnownAnswers) {
  // terra's elev.tif (tests/data/dem/SOURCE.md): 95 x 90 samples of 30 arc-seconds,
  // geographic WGS 84, north edge 50.191667 N; no-data outside the border.
  const std::string path = test::sourcePath("tests/data/dem/luxembourg_30s.tif");
  ASSERT_TRUE(isDemFile(path));
  const Heightfield hf = loadHeightfield(path);
  ASSERT_EQ(hf.width, 95);
  ASSERT_EQ(hf.height, 90);
  EXPECT_TRUE(hf.heightsInMetres);
  const double middleLatitude = 50.191667 - 45.0 / 120.0;  // 49.816667 N
  EXPECT_NEAR(hf.spacingMetres.x, metresPerDegreeOfLongitude(middleLatitude) / 120.0, 0.01);
  EXPECT_NEAR(hf.spacingMetres.y, metresPerDegreeOfLatitude(middleLatitude) / 120.0, 0.01);
  EXPECT_NEAR(hf.spacingMetres.x, 599.73, 0.05);
  EXPECT_NEAR(hf.spacingMetres.y, 926.88, 0.05);

  // Which samples were no-data, read straight from the file.
  GDALAllRegister();
  std::vector<float> raw(95 * 90);
  int hasNoData = 0;
  {
    GDALDataset* ds = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
    ASSERT_NE(ds, nullptr);
    GDALRasterBand* band = ds->GetRasterBand(1);
    const double noData = band->GetNoDataValue(&hasNoData);
    ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, 95, 90, raw.data(), 95, 90, GDT_Float32, 0, 0),
              CE_None);
    for (float& v : raw)
      if (!std::isfinite(v) || (hasNoData && v == float(noData))) v = NAN;
    GDALClose(ds);
  }
  ASSERT_TRUE(hasNoData);
  long holes = 0;
  for (float v : raw) holes += std::isnan(v);
  EXPECT_EQ(holes, 3942);
  EXPECT_EQ(hf.noDataFilled, holes);  // --stats: heightmap_no_data_filled

  // terra's tinytest/test_global.R: rows 1 to 50 (1-based, from the north) set to NA, the
  // rest sum to 717627 with mean 304.33715, minimum 141 and maximum 432. This checks the
  // values, their units and the map's orientation (north is row 0) through our loader.
  double sum = 0.0, lo = 1e9, hi = -1e9;
  long count = 0;
  for (int z = 50; z < 90; ++z)
    for (int x = 0; x < 95; ++x) {
      if (std::isnan(raw[size_t(z) * 95 + size_t(x)])) continue;
      const double v = hf.at(x, z);
      sum += v, ++count, lo = std::min(lo, v), hi = std::max(hi, v);
    }
  EXPECT_DOUBLE_EQ(sum, 717627.0);
  EXPECT_NEAR(sum / double(count), 304.33715, 1e-5);
  EXPECT_DOUBLE_EQ(lo, 141.0);
  EXPECT_DOUBLE_EQ(hi, 432.0);

  // Valid samples keep their values; filled ones lie between their neighbours' heights
  // (inverse-distance weights are a convex combination), never at the no-data value.
  float validLo = 1e9f, validHi = -1e9f;
  for (size_t i = 0; i < raw.size(); ++i)
    if (!std::isnan(raw[i]))
      validLo = std::min(validLo, raw[i]), validHi = std::max(validHi, raw[i]);
  EXPECT_FLOAT_EQ(validLo, 141.0f);
  EXPECT_FLOAT_EQ(validHi, 547.0f);
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!std::isnan(raw[i])) {
      ASSERT_EQ(hf.values[i], raw[i]) << "sample " << i;
    } else {
      ASSERT_GE(hf.values[i], validLo) << "filled sample " << i;
      ASSERT_LE(hf.values[i], validHi) << "filled sample " << i;
    }
  }

  // A scene with nothing but the path gets the map's true extent: 56.4 x 82.5 km.
  const TerrainFrame f = TerrainFrame::from(TerrainDesc{}, hf);
  EXPECT_NEAR(f.cellMetres.x * hf.cellsX(), 94 * 599.73, 5.0);
  EXPECT_NEAR(f.cellMetres.y * hf.cellsZ(), 89 * 926.88, 5.0);
}
