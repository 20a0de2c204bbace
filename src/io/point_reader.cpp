#include "io/point_reader.h"

#include <algorithm>
#include <filesystem>

#include "crs/crs.h"
#include "core/error.h"
#include "io/path_util.h"

namespace tinopt {
namespace {

bool is_text(const std::string& ext) { return ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".pts"; }
bool is_las(const std::string& ext) { return ext == ".las" || ext == ".laz"; }
bool is_raster(const std::string& ext) {
  for (const char* e : {".tif", ".tiff", ".asc", ".img", ".vrt", ".dem", ".bil", ".flt", ".nc"})
    if (ext == e) return true;
  return false;
}
bool is_vector(const std::string& ext) {
  for (const char* e : {".shp", ".gpkg", ".geojson", ".json", ".fgb", ".gml", ".kml", ".sqlite"})
    if (ext == e) return true;
  return false;
}

PointCloud read_raster(const std::string& path, const RasterReadOptions& options, InputFileReport& file,
                       const ProgressFn& progress) {
  RasterReadStats st;
  PointCloud cloud = read_raster_points(path, options, &st, progress);
  file.format = "raster";
  file.records = st.pixels;
  file.dropped["nodata"] = st.nodata;
  if (st.masked) file.dropped["mask"] = st.masked;
  if (st.isolated) file.dropped["isolated"] = st.isolated;
  return cloud;
}

}  // namespace

void for_each_point_file(const std::vector<std::string>& paths, const PointReadOptions& options,
                         const PointFileSink& sink, PointReadReport* report, const ProgressFn& progress, bool in_runs) {
  if (paths.empty()) throw Error("no input files given");
  // --crs replaces whatever the files say.
  const std::string crs_override = options.crs.empty() ? std::string() : crs_from_user_input(options.crs);
  std::string first_crs;
  std::size_t total = 0;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::string& path = paths[k];
    const std::string ext = lower_extension(path);
    // Each file gets an equal share of the progress bar.
    ProgressFn part;
    if (progress)
      part = [&, k](double f) { progress((static_cast<double>(k) + f) / static_cast<double>(paths.size())); };
    PointCloud cloud;
    InputFileReport file;
    file.path = path;
    // Every run and the file's last points: --crs, then the check that the files agree, before any is handed on.
    bool checked = false;
    auto own_crs = [&](PointCloud& c) {
      if (!crs_override.empty()) c.crs = crs_override;
      if (checked) return;
      checked = true;
      if (k > 0 && !c.crs.empty() && !first_crs.empty() && c.crs != first_crs)
        throw Error(path + ": its CRS differs from that of " + paths.front());
      if (first_crs.empty()) first_crs = c.crs;
    };
    std::size_t handed = 0;
    PointRunFn runs;
    if (in_runs)
      runs = [&](PointCloud& run) {
        own_crs(run);
        handed += run.points.size();
        sink(k, std::move(run), file, false);
      };
    if (is_text(ext)) {
      file.format = "text";
      cloud = read_text_points(path, options.text, nullptr, part, runs);
    } else if (is_las(ext)) {
      LasReadStats las;
      file.format = "las";
      cloud = read_las_points(path, options.las, &las, part, runs);
      file.records = static_cast<std::size_t>(las.records);
      for (const auto& [why, n] : {std::pair{"withheld", las.dropped_withheld}, std::pair{"noise", las.dropped_noise},
                                   std::pair{"class", las.dropped_class}, std::pair{"returns", las.dropped_returns}})
        file.dropped[why] = static_cast<std::size_t>(n);
      file.warnings = std::move(las.warnings);
    } else if (is_raster(ext) || (!is_vector(ext) && is_gdal_raster(path))) {
      cloud = read_raster(path, options.raster, file, part);
    } else if (is_vector(ext)) {
      VectorReadStats st;
      cloud = read_vector_points(path, options.vector, &st, part);
      file.format = "vector";
      file.records = st.features;
      if (!options.vector.z_field.empty()) file.dropped["null z"] = st.null_z;
      if (st.no_geometry) file.dropped["no geometry"] = st.no_geometry;
    } else {
      throw Error(path + ": unknown point file type '" + ext +
                  "' (supported: .xyz .txt .csv .pts .las, GDAL rasters such as .tif .asc, OGR point layers such as"
                  " .shp .gpkg .geojson)");
    }
    own_crs(cloud);
    // One outline per input: the rings of several rasters could overlap, so only a single input keeps its own.
    if (paths.size() > 1 && !cloud.outline.empty()) {
      file.warnings.push_back("several inputs: the TIN covers the hull of all their points, not this raster's outline");
      cloud.outline.clear();
    }
    file.points = handed + cloud.points.size();
    if (file.records == 0) file.records = file.points;
    file.crs = cloud.crs;
    total += file.points;
    if (report) report->files.push_back(file);
    sink(k, std::move(cloud), file, true);
  }
  if (report) report->points = total;
}

PointCloud read_points(const std::vector<std::string>& paths, const PointReadOptions& options,
                       PointReadReport* report, const ProgressFn& progress) {
  PointCloud all;
  for_each_point_file(
      paths, options,
      [&](std::size_t, PointCloud&& cloud, const InputFileReport&, bool) {
        if (all.crs.empty()) all.crs = cloud.crs;
        all.lonlat_named = all.lonlat_named || cloud.lonlat_named;
        if (paths.size() == 1) all.outline = std::move(cloud.outline);
        if (all.points.empty())
          all.points = std::move(cloud.points);
        else
          all.points.insert(all.points.end(), cloud.points.begin(), cloud.points.end());
      },
      report, progress);
  return all;
}

}  // namespace tinopt
