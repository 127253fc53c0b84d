// Digital elevation models through GDAL (gdal.org): GeoTIFF, USGS DEM, SRTM .hgt, ESRI
// ASCII and binary grids, DTED and the other rasters GDAL opens. Their heights are
// elevations (metres; feet are converted), and their grid spacing comes from the
// georeferencing, so that a DEM renders at its true scale with nothing but its path.
#pragma once

#include <string>

#include "terrain/heightfield.h"

namespace terra {

// Whether path is read by GDAL: the DEM formats by extension (dem, hgt, asc, bil, bt,
// dt0-dt2, grd, img, vrt), and TIFFs that carry georeferencing (plain TIFFs stay
// images: integer samples map to [0, 1]).
bool isDemFile(const std::string& path);

// Band 1 of a DEM as a heightfield in metres (heightsInMetres), with spacingMetres set
// from the georeferencing: projected grids by their linear unit, geographic ones
// (degrees) by the length of a degree at the map's middle latitude; a grid without a
// reference system is taken to be in metres. No-data samples (and NaNs) are filled by
// GDAL's inverse-distance interpolation from the valid ones, with a warning on stderr
// naming how many. Throws InputError naming the file when GDAL cannot read it, when it is
// smaller than 2x2, or when no sample is valid.
Heightfield loadDem(const std::string& path);

}  // namespace terra
