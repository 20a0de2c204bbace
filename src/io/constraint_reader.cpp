#include "io/constraint_reader.h"

#include <cmath>

#include "core/error.h"
#include "crs/crs.h"
#include "crs/gdal_util.h"
#include "io/ogr_layer.h"

namespace tinopt {
namespace {

enum class Want { Lines, Polygons };

bool is_wanted(OGRwkbGeometryType t, Want want) {
  const OGRwkbGeometryType f = wkbFlatten(t);
  if (want == Want::Polygons) return f == wkbPolygon || f == wkbMultiPolygon;
  return f == wkbLineString || f == wkbMultiLineString || f == wkbPolygon || f == wkbMultiPolygon;
}

const char* what(Want want) { return want == Want::Lines ? "lines" : "polygons"; }

OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, Want want) {
  for (OGRLayer* l : ds.GetLayers())
    if (is_wanted(l->GetGeomType(), want)) return l;
  for (OGRLayer* l : ds.GetLayers())  // GeoJSON and others without a declared type: checked per feature
    if (wkbFlatten(l->GetGeomType()) == wkbUnknown) return l;
  throw Error(path + ": no layer of " + what(want) + " (layers: " + layer_list(ds) + ")");
}

class Reader {
 public:
  Reader(const std::string& path, const std::string& target_crs, Want want, ConstraintFileReport& report)
      : path_(path), target_(target_crs), want_(want), r_(report) {}

  std::vector<ConstraintLine> read() {
    GdalQuiet quiet;
    DatasetPtr ds = open_vector_dataset(path_);
    OGRLayer* layer = choose_layer(*ds, path_, want_);
    r_.path = path_;
    r_.layer = layer->GetName();
    const LayerCrs crs = layer_crs(*layer);
    swap_xy_ = crs.swap_xy;
    layer->ResetReading();
    for (const auto& feature : *layer) {
      ++r_.features;
      where_ = path_ + ": layer " + r_.layer + ", feature " + std::to_string(r_.features);
      const OGRGeometry* g = feature->GetGeometryRef();
      if (!g || g->IsEmpty()) {
        drop("has no geometry");
        continue;
      }
      if (!is_wanted(g->getGeometryType(), want_))
        throw Error(where_ + " is a " + OGRGeometryTypeToName(g->getGeometryType()) + ", not one of the " +
                    what(want_) + " this option reads");
      add_geometry(*g);
    }
    if (lines_.empty())
      throw Error(path_ + ": layer " + r_.layer + " holds no usable " + what(want_) + " (" +
                  std::to_string(r_.features) + " features)");
    in_target_crs(crs.wkt);
    return std::move(lines_);
  }

 private:
  void drop(const std::string& why) {
    ++r_.dropped;
    r_.warnings.push_back(where_ + " " + why + ": skipped");
  }

  void add_geometry(const OGRGeometry& g) {
    switch (wkbFlatten(g.getGeometryType())) {
      case wkbLineString: add_curve(*g.toLineString(), false); break;
      case wkbMultiLineString:
        for (const OGRLineString* l : *g.toMultiLineString()) add_curve(*l, false);
        break;
      case wkbPolygon:
        for (const OGRLinearRing* ring : *g.toPolygon()) add_curve(*ring, true);
        break;
      case wkbMultiPolygon:
        for (const OGRPolygon* p : *g.toMultiPolygon())
          for (const OGRLinearRing* ring : *p) add_curve(*ring, true);
        break;
      default: break;
    }
  }

  void add_curve(const OGRSimpleCurve& c, bool closed) {
    ConstraintLine line;
    line.has_z = c.Is3D();
    line.where = where_;
    for (int i = 0; i < c.getNumPoints(); ++i) {
      const double x = swap_xy_ ? c.getY(i) : c.getX(i), y = swap_xy_ ? c.getX(i) : c.getY(i);
      const double z = line.has_z ? c.getZ(i) : 0;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw Error(where_ + ": point " + std::to_string(i + 1) + " has a coordinate that is not a number");
      if (!line.points.empty() && line.points.back().x == x && line.points.back().y == y) continue;
      line.points.push_back({x, y, z});
    }
    const bool ring = closed || want_ == Want::Polygons;
    if (ring && line.points.size() > 1 && line.points.front().x == line.points.back().x &&
        line.points.front().y == line.points.back().y)
      line.points.pop_back();
    if (line.points.size() < (ring ? 3u : 2u)) {
      drop(ring ? "has a ring of fewer than 3 distinct points" : "has a line of fewer than 2 distinct points");
      return;
    }
    if (closed && want_ == Want::Lines) line.points.push_back(line.points.front());  // a ring as a breakline
    ++r_.lines;
    r_.lines_2d += !line.has_z;
    r_.points += line.points.size();
    lines_.push_back(std::move(line));
  }

  void in_target_crs(const std::string& from) {
    if (from.empty() || target_.empty()) {
      if (from.empty() != target_.empty())
        r_.crs_note = from.empty() ? "no CRS: taken to be the points' CRS" : "the points have no CRS: the layer's is ignored";
      return;
    }
    const std::string code = crs_epsg_code(from);
    if (from == target_ || (!code.empty() && code == crs_epsg_code(target_))) return;  // same CRS, other WKT
    try {
      for (ConstraintLine& l : lines_) transform_points(l.points, from, target_);
    } catch (const Error& e) {
      throw Error(path_ + ": layer " + r_.layer + ": cannot transform to the points' CRS: " + e.what());
    }
    r_.crs_note = "transformed from " + crs_name(from);
  }

  const std::string& path_;
  const std::string& target_;
  Want want_;
  ConstraintFileReport& r_;
  bool swap_xy_ = false;
  std::string where_;
  std::vector<ConstraintLine> lines_;
};

std::vector<ConstraintLine> read_layer(const std::string& path, const std::string& target_crs, Want want,
                                       ConstraintFileReport* report) {
  ConstraintFileReport r;
  std::vector<ConstraintLine> lines = Reader(path, target_crs, want, r).read();
  if (report) *report = std::move(r);
  return lines;
}

}  // namespace

std::vector<ConstraintLine> read_breaklines(const std::string& path, const std::string& target_crs,
                                            ConstraintFileReport* report) {
  return read_layer(path, target_crs, Want::Lines, report);
}

std::vector<ConstraintLine> read_boundary(const std::string& path, const std::string& target_crs,
                                          ConstraintFileReport* report) {
  return read_layer(path, target_crs, Want::Polygons, report);
}

}  // namespace tinopt
