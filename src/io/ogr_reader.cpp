#include "io/ogr_reader.h"

#include <cstdlib>
#include <memory>
#include <vector>

#include "crs/crs.h"
#include "core/error.h"
#include "crs/gdal_util.h"
#include "io/ogr_layer.h"

namespace tinopt {
namespace {

bool is_point_type(OGRwkbGeometryType t) {
  const OGRwkbGeometryType f = wkbFlatten(t);
  return f == wkbPoint || f == wkbMultiPoint;
}

std::string type_name(OGRwkbGeometryType t) { return OGRGeometryTypeToName(t); }

OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, const std::string& wanted) {
  if (!wanted.empty()) {
    OGRLayer* l = ds.GetLayerByName(wanted.c_str());
    if (!l) throw Error(path + ": no layer '" + wanted + "' (layers: " + layer_list(ds) + ")");
    return l;
  }
  // Unknown type (GeoJSON with mixed or no features, some SQLite tables): accepted, checked per feature.
  for (OGRLayer* l : ds.GetLayers())
    if (is_point_type(l->GetGeomType())) return l;
  for (OGRLayer* l : ds.GetLayers())
    if (wkbFlatten(l->GetGeomType()) == wkbUnknown) return l;
  if (ds.GetLayerCount() == 1) {
    OGRLayer* l = ds.GetLayer(0);
    throw Error(path + ": layer " + l->GetName() + " has " + type_name(l->GetGeomType()) +
                " geometries, not points");
  }
  throw Error(path + ": no point layer (layers: " + layer_list(ds) + ")");
}

}  // namespace

PointCloud read_vector_points(const std::string& path, const VectorPointReadOptions& options, VectorReadStats* stats,
                              const ProgressFn& progress) {
  GdalQuiet quiet;
  DatasetPtr ds = open_vector_dataset(path);
  OGRLayer* layer = choose_layer(*ds, path, options.layer);
  const std::string lname = layer->GetName();
  const OGRwkbGeometryType ltype = layer->GetGeomType();
  if (wkbFlatten(ltype) != wkbUnknown && !is_point_type(ltype))
    throw Error(path + ": layer " + lname + " has " + type_name(ltype) + " geometries, not points");
  int zfield = -1;
  if (!options.z_field.empty()) {
    OGRFeatureDefn* defn = layer->GetLayerDefn();
    zfield = defn->GetFieldIndex(options.z_field.c_str());
    if (zfield < 0) {
      std::string names;
      for (int i = 0; i < defn->GetFieldCount(); ++i) names += (i ? ", " : "") + std::string(defn->GetFieldDefn(i)->GetNameRef());
      throw Error(path + ": layer " + lname + " has no field '" + options.z_field + "' (fields: " +
                  (names.empty() ? "none" : names) + ")");
    }
    const OGRFieldType ft = defn->GetFieldDefn(zfield)->GetType();
    if (ft != OFTInteger && ft != OFTInteger64 && ft != OFTReal)
      throw Error(path + ": field '" + options.z_field + "' of layer " + lname + " is " +
                  OGRFieldDefn::GetFieldTypeName(ft) + ", not numeric");
  } else if (wkbFlatten(ltype) != wkbUnknown && !wkbHasZ(ltype)) {
    throw Error(path + ": layer " + lname + " has 2D points; give --z-field NAME");
  }

  PointCloud cloud;
  const LayerCrs lcrs = layer_crs(*layer);
  cloud.crs = lcrs.wkt;
  const bool swap_xy = lcrs.swap_xy;
  const GIntBig total = layer->GetFeatureCount(FALSE);
  if (total > 0) cloud.points.reserve(static_cast<std::size_t>(total));

  VectorReadStats st;
  st.layer = lname;
  auto add = [&](const OGRPoint& p, double z) {
    cloud.points.push_back(swap_xy ? Vec3{p.getY(), p.getX(), z} : Vec3{p.getX(), p.getY(), z});
  };
  layer->ResetReading();
  for (const auto& feature : *layer) {
    ++st.features;
    if (progress && total > 0 && st.features % 65536 == 0)
      progress(std::min(1.0, static_cast<double>(st.features) / static_cast<double>(total)));
    const OGRGeometry* g = feature->GetGeometryRef();
    if (!g || g->IsEmpty()) {
      ++st.no_geometry;
      continue;
    }
    const OGRwkbGeometryType gt = wkbFlatten(g->getGeometryType());
    const std::string where = path + ": layer " + lname + ", feature " + std::to_string(feature->GetFID());
    if (gt != wkbPoint && gt != wkbMultiPoint)
      throw Error(where + " is a " + type_name(g->getGeometryType()) + ", not a point");
    double zf = 0;
    if (zfield >= 0) {
      if (!feature->IsFieldSetAndNotNull(zfield)) {
        ++st.null_z;
        continue;
      }
      zf = feature->GetFieldAsDouble(zfield);
    } else if (!g->Is3D()) {
      throw Error(where + " is a 2D point; give --z-field NAME");
    }
    if (gt == wkbPoint) {
      const OGRPoint& p = *g->toPoint();
      add(p, zfield >= 0 ? zf : p.getZ());
    } else {
      for (const OGRPoint* p : *g->toMultiPoint())
        if (!p->IsEmpty()) add(*p, zfield >= 0 ? zf : p->getZ());
    }
  }
  if (progress) progress(1.0);
  if (stats) *stats = st;
  return cloud;
}

}  // namespace tinopt
