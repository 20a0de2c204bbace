#include "point_reader.h"

#include <algorithm>
#include <filesystem>

#include "error.h"

namespace tinopt {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_text(const std::string& ext) { return ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".pts"; }

}  // namespace

PointCloud read_points(const std::vector<std::string>& paths, const PointReadOptions& options,
                       PointReadReport* report, const ProgressFn& progress) {
  if (paths.empty()) throw Error("no input files given");
  PointCloud all;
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
    if (is_text(ext)) {
      cloud = read_text_points(path, options.text, nullptr, part);
      file.format = "text";
    } else {
      throw Error(path + ": unknown point file type '" + ext + "' (supported: .xyz .txt .csv .pts)");
    }
    if (k > 0 && !cloud.crs.empty() && !all.crs.empty() && cloud.crs != all.crs)
      throw Error(path + ": its CRS differs from that of " + paths.front());
    if (all.crs.empty()) all.crs = cloud.crs;
    all.lonlat_named = all.lonlat_named || cloud.lonlat_named;
    file.points = cloud.points.size();
    if (file.records == 0) file.records = file.points;
    file.crs = cloud.crs;
    if (all.points.empty())
      all.points = std::move(cloud.points);
    else
      all.points.insert(all.points.end(), cloud.points.begin(), cloud.points.end());
    if (report) report->files.push_back(std::move(file));
  }
  if (report) report->points = all.points.size();
  return all;
}

}  // namespace tinopt
