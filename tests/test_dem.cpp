// DEMs through GDAL (terrain/dem.h): heights in metres and the grid spacing from the
// georeferencing, projected or geographic; no-data filled; bad files named; the real
// USGS DEM of St Helens (shared asset) at its true scale.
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
  // At latitude 60 a degree of longitude is half a degree of latitude's length.
  EXPECT_NEAR(hf.spacingMetres.x, 0.001 * 111320.0 * std::cos(60.0 * M_PI / 180.0), 0.05);
  EXPECT_NEAR(hf.spacingMetres.y, 110.574, 1e-6);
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
