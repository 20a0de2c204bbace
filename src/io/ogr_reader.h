// OGR point layers -> points: shapefile, GeoPackage, GeoJSON, FlatGeobuf, GML, KML, SQLite, ...
//
// Every POINT gives one point and every MULTIPOINT one per member. z is the geometry's Z, or the numeric
// attribute z_field when given (which then wins over the geometry's Z). Features without geometry, with
// an empty one, or with a null z_field value are dropped and counted. The layer is options.layer, or the
// first layer of point type. The CRS is the layer's; x = easting/longitude whatever the CRS's axis order.
#pragma once
#include <cstddef>
#include <string>

#include "core/point_cloud.h"
#include "core/progress.h"

namespace tinopt {

struct VectorPointReadOptions {
  std::string z_field;  // --z-field: numeric attribute holding the height
  std::string layer;    // --layer: the layer to read; empty = the first point layer
};

struct VectorReadStats {
  std::string layer;          // the layer read
  std::size_t features = 0;   // features seen
  std::size_t null_z = 0;     // features dropped: z_field null or unset
  std::size_t no_geometry = 0;  // features dropped: no or empty geometry
};

// Throws Error naming the file (and layer / feature id) when OGR cannot open it, there is no point layer,
// the layer holds other geometries (lines, polygons), the points are 2D and no z_field is given, or
// z_field is not a numeric field of the layer.
PointCloud read_vector_points(const std::string& path, const VectorPointReadOptions& options,
                              VectorReadStats* stats = nullptr, const ProgressFn& progress = {});

}  // namespace tinopt
