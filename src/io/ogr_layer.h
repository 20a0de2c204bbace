// What the OGR readers share: opening a vector dataset, listing its layers, and a layer's CRS with the
// axis order its coordinates are stored in. GDAL types: include it from io/*.cpp only.
#pragma once
#include <memory>
#include <string>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

namespace tinopt {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

// Throws Error "PATH: cannot open as a vector dataset: ..." when OGR cannot open it.
DatasetPtr open_vector_dataset(const std::string& path);

// "roads (Line String), area (Polygon)", or "none".
std::string layer_list(GDALDataset& ds);

struct LayerCrs {
  std::string wkt;       // "" when the layer has none (GeoPackage's "Undefined" placeholders included)
  bool swap_xy = false;  // the layer's x is the CRS's northing/latitude (stored in the CRS's lat/lon order)
};
LayerCrs layer_crs(OGRLayer& layer);

}  // namespace tinopt
