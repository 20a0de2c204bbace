#include "io/vector_writer.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string_view>

#include "core/error.h"
#include "io/ogr_dataset.h"

namespace tinopt {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void check_crs(const std::string& path, const std::string& crs) {
  if (crs.empty()) return;
  GdalQuiet quiet;
  OGRSpatialReference srs;
  if (srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE)
    throw Error(path + ": cannot use the CRS '" + crs.substr(0, 60) + "'" + GdalQuiet::last_message());
}

// Layer creation options per driver.
std::vector<std::string> layer_options(const std::string& driver) {
  if (driver == "CSV") return {"GEOMETRY=AS_WKT"};
  if (driver == "GeoJSON") return {"WRITE_BBOX=YES"};
  return {};
}

}  // namespace

std::string vector_drivers(std::string_view sep, std::string_view last) {
  std::vector<std::string> v;
  for (const VectorFormat& f : kVectorFormats.rows) v.emplace_back(f.driver);
  return join(v, sep, last);
}

std::string vector_extensions(std::string_view sep, std::string_view last) {
  std::vector<std::string> v;
  for (const VectorFormat& f : kVectorFormats.rows)
    for (const char* e : f.extensions)
      if (e) v.emplace_back(e);
  return join(v, sep, last);
}

std::string vector_driver_for(const std::string& path, const std::string& driver) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (!driver.empty()) {
    const std::string d = lower(driver);
    for (const VectorFormat& f : kVectorFormats.rows) {
      if (d != f.name && d != lower(f.driver) && d != f.alias) continue;
      // The shapefile driver turns a name without .shp into a folder of layers.
      if (std::string_view(f.driver) == "ESRI Shapefile" && ext != f.extensions[0])
        throw Error(path + ": a shapefile's name must end in .shp");
      return f.driver;
    }
    throw Error(path + ": unknown vector format '" + driver + "' (" + vector_drivers() + ")");
  }
  for (const VectorFormat& f : kVectorFormats.rows)
    for (const char* e : f.extensions)
      if (e && ext == e) return f.driver;
  throw Error(path + ": unknown vector format '" + ext + "': use " + vector_extensions() +
              ", or name the format with -f");
}

void check_vector_output(const std::string& path, const VectorWriteOptions& options) {
  const std::string driver = vector_driver_for(path, options.driver);
  check_dataset_path(path, driver, options.overwrite);
  check_crs(path, options.crs);
}

void write_contours(const std::vector<ContourLine>& lines, const std::string& path, const ContourWriteOptions& options) {
  const std::string driver = vector_driver_for(path, options.vector.driver);
  check_crs(path, options.vector.crs);
  OgrDataset out(path, driver, options.vector.overwrite);
  const bool dxf = driver == "DXF";  // no attribute fields: the height goes into Z
  const bool three_d = options.three_d || dxf;
  OGRLayer* layer = out.create_layer(three_d ? wkbLineString25D : wkbLineString, dxf ? "" : options.vector.crs,
                                     layer_options(driver));
  const bool index = options.index_every > 0;
  if (!dxf) {
    out.add_field(layer, "ID", OFTInteger);
    out.add_field(layer, options.elev_field.c_str(), OFTReal);
    if (index) out.add_field(layer, "INDEX", OFTInteger);
  }
  OGRFeature feature(layer->GetLayerDefn());
  const int f_id = feature.GetFieldIndex("ID"), f_elev = feature.GetFieldIndex(options.elev_field.c_str()),
            f_index = feature.GetFieldIndex("INDEX");
  std::vector<double> xs, ys, zs;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const ContourLine& line = lines[i];
    xs.clear();
    ys.clear();
    zs.clear();
    for (const Vec3& p : line.points) {
      xs.push_back(p.x);
      ys.push_back(p.y);
      zs.push_back(line.level);
    }
    auto geom = std::make_unique<OGRLineString>();
    geom->setPoints(static_cast<int>(xs.size()), xs.data(), ys.data(), three_d ? zs.data() : nullptr);
    if (!three_d) geom->flattenTo2D();
    feature.SetGeometryDirectly(geom.release());
    if (!dxf) {
      feature.SetField(f_id, static_cast<GIntBig>(i));
      feature.SetField(f_elev, line.level);
      if (index) {
        const long long k = static_cast<long long>(line.level_index) + options.first_level_number;
        feature.SetField(f_index, k % options.index_every == 0 ? 1 : 0);
      }
    }
    out.write(layer, feature, static_cast<long long>(i));
  }
  out.commit();
}

void write_tin_polygons(const Tin& tin, const std::string& path, const VectorWriteOptions& options) {
  const std::string driver = vector_driver_for(path, options.driver);
  check_crs(path, options.crs);
  OgrDataset out(path, driver, options.overwrite);
  const bool dxf = driver == "DXF";
  OGRLayer* layer = out.create_layer(wkbPolygon25D, dxf ? "" : options.crs, layer_options(driver));
  if (!dxf) {
    out.add_field(layer, "SLOPE_DEG", OFTReal);
    out.add_field(layer, "ASPECT_DEG", OFTReal);
  }
  OGRFeature feature(layer->GetLayerDefn());
  const int f_slope = feature.GetFieldIndex("SLOPE_DEG"), f_aspect = feature.GetFieldIndex("ASPECT_DEG");
  // One polygon edited in place: no allocation per triangle.
  auto* poly = new OGRPolygon();
  auto* ring = new OGRLinearRing();
  ring->set3D(TRUE);
  ring->setNumPoints(4);
  poly->addRingDirectly(ring);
  poly->set3D(TRUE);
  feature.SetGeometryDirectly(poly);
  ring = feature.GetGeometryRef()->toPolygon()->getExteriorRing();
  const double deg = 180.0 / M_PI;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Triangle& tri = tin.triangles[t];
    const Vec3 a = tin.vertices[tri[0]];
    Vec3 b = tin.vertices[tri[1]], c = tin.vertices[tri[2]];
    Vec3 n = cross(b - a, c - a);
    if (n.z < 0) {  // a clockwise triangle: written counter-clockwise, normal up
      std::swap(b, c);
      n = -1.0 * n;
    }
    ring->setPoint(0, a.x, a.y, a.z);
    ring->setPoint(1, b.x, b.y, b.z);
    ring->setPoint(2, c.x, c.y, c.z);
    ring->setPoint(3, a.x, a.y, a.z);
    // The downslope direction is the normal's horizontal part; atan2(east, north) is clockwise from north.
    const double h = std::hypot(n.x, n.y);
    if (!dxf) {
      feature.SetField(f_slope, std::atan2(h, n.z) * deg);
      double aspect = -1;
      if (h > 0) {
        aspect = std::atan2(n.x, n.y) * deg;
        if (aspect < 0) aspect += 360;
        if (aspect >= 360) aspect -= 360;
      }
      feature.SetField(f_aspect, aspect);
    }
    out.write(layer, feature, static_cast<long long>(t));
  }
  out.commit();
}

}  // namespace tinopt
