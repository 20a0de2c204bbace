// Planted violation: OGRSpatialReference belongs to crs/ only, even where GDAL is allowed.
#include <ogr_spatialref.h>
