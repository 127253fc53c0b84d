// DEMs through GDAL (terrain/dem.h): heights in metres and the grid spacing from the
// georeferencing, projected or geographic; no-data filled; bad files named; the real
// USGS DEM of St Helens (shared asset) at its true scale.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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
