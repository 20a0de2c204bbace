#include "io/ogr_layer.h"

#include <cstdlib>
#include <vector>

#include "core/error.h"
#include "crs/crs.h"
#include "crs/gdal_util.h"

namespace tinopt {
namespace {

// True when the layer's x is the CRS's northing/latitude axis (data stored in the CRS's lat/lon order).
bool stored_north_first(const OGRSpatialReference& srs) {
  const std::vector<int>& mapping = srs.GetDataAxisToSRSAxisMapping();
  if (mapping.empty()) return false;
  OGRAxisOrientation o = OAO_Other;
  srs.GetAxis(srs.IsProjected() ? "PROJCS" : "GEOGCS", std::abs(mapping[0]) - 1, &o);
  return o == OAO_North || o == OAO_South;
}

}  // namespace

DatasetPtr open_vector_dataset(const std::string& path) {
  gdal_register_once();
  GdalQuiet quiet;
  DatasetPtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) throw Error(path + ": cannot open as a vector dataset" + GdalQuiet::last_message());
  return ds;
}

std::string layer_list(GDALDataset& ds) {
  std::string s;
  for (OGRLayer* l : ds.GetLayers()) {
    if (!s.empty()) s += ", ";
    s += std::string(l->GetName()) + " (" + OGRGeometryTypeToName(l->GetGeomType()) + ")";
  }
  return s.empty() ? "none" : s;
}

LayerCrs layer_crs(OGRLayer& layer) {
  LayerCrs c;
  const OGRSpatialReference* srs = layer.GetSpatialRef();
  // GeoPackage writes srs_id 0 / -1 for "no CRS" and GDAL reads them back as these placeholders.
  if (srs && srs->GetName() && std::string(srs->GetName()).starts_with("Undefined ")) srs = nullptr;
  if (!srs) return c;
  char* wkt = nullptr;
  if (srs->exportToWkt(&wkt) == OGRERR_NONE && wkt) c.wkt = crs_normalize(wkt);
  CPLFree(wkt);
  c.swap_xy = stored_north_first(*srs);
  return c;
}

}  // namespace tinopt
