#include "io/ogr_dataset.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "io/cleanup.h"
#include "io/output_dir.h"
#include "io/output_time.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

constexpr long long kBatch = 100000;  // features per GeoPackage transaction

}  // namespace

void check_dataset_path(const std::string& path, const std::string& driver, bool overwrite) {
  std::error_code ec;
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error(path + ": output folder " + dir.string() + " does not exist");
  if (fs::is_directory(path, ec)) throw Error(path + ": output is a folder, expected a file name");
  if (overwrite) return;
  const std::vector<std::string> existing = existing_dataset_files(path, driver);
  if (!existing.empty())
    throw Error(path + ": output exists" + (existing.front() == path ? "" : " (" + existing.front() + ")") +
                "; use --overwrite to replace it");
}

OgrDataset::OgrDataset(std::string path, std::string driver, bool overwrite)
    : path_(std::move(path)), driver_(std::move(driver)), overwrite_(overwrite) {
  check_dataset_path(path_, driver_, overwrite_);
  recover_interrupted_swaps(fs::path(path_).parent_path().string());
  gdal_register_once();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver_.c_str());
  if (!drv) throw Error(path_ + ": GDAL has no " + driver_ + " driver");
  // A temporary folder next to the target: same file system, so the final renames are atomic.
  const fs::path p(path_);
  std::string name = p.filename().string();
  name.insert(0, 1, '.');
  name.append(".").append(std::to_string(getpid())).append(".tmp");
  temp_dir_ = (p.parent_path() / name).string();
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
  if (!fs::create_directory(temp_dir_, ec))
    throw Error(path_ + ": cannot create temporary folder " + temp_dir_ + ": " + ec.message());
  cleanup_ = std::make_unique<CleanupOnSignal>(temp_dir_, true);
  const std::string inner = (fs::path(temp_dir_) / p.filename()).string();
  // A fresh file nobody else reads: no fsync per transaction, and a page cache big enough for the R-tree.
  CPLSetThreadLocalConfigOption("OGR_SQLITE_SYNCHRONOUS", "OFF");
  CPLSetThreadLocalConfigOption("OGR_SQLITE_CACHE", "512");
  // GeoPackage's last_change: output_time(), not the clock, so the same job writes the same bytes.
  if (!CPLGetConfigOption("OGR_CURRENT_DATE", nullptr)) {
    CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", output_time_text("%Y-%m-%dT%H:%M:%S.000Z").c_str());
    current_date_set_ = true;
  }
  ds_ = drv->Create(inner.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  CPLSetThreadLocalConfigOption("OGR_SQLITE_SYNCHRONOUS", nullptr);
  CPLSetThreadLocalConfigOption("OGR_SQLITE_CACHE", nullptr);
  if (!ds_) {
    if (current_date_set_) CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", nullptr);
    fs::remove_all(temp_dir_, ec);
    throw Error(path_ + ": cannot create the " + driver_ + " dataset" + GdalQuiet::last_message());
  }
}

OgrDataset::~OgrDataset() {
  if (current_date_set_) CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", nullptr);
  if (committed_) return;
  if (ds_) GDALClose(ds_);
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
}

void OgrDataset::fail(const std::string& what) const { throw Error(path_ + ": " + what + GdalQuiet::last_message()); }

OGRLayer* OgrDataset::create_layer(OGRwkbGeometryType type, const std::string& crs,
                                   const std::vector<std::string>& options) {
  OGRSpatialReference* srs = nullptr;
  if (!crs.empty()) {
    srs = new OGRSpatialReference();
    srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (srs->SetFromUserInput(crs.c_str()) != OGRERR_NONE) {
      srs->Release();
      fail("cannot use the CRS '" + crs.substr(0, 60) + "'");
    }
  }
  CPLStringList opts;
  for (const std::string& o : options) opts.AddString(o.c_str());
  if (driver_ == "ESRI Shapefile") {  // the .dbf header's date: output_time() too
    opts.SetNameValue("DBF_DATE_LAST_UPDATE", output_time_text("%Y-%m-%d").c_str());
  }
  OGRLayer* layer = ds_->CreateLayer(fs::path(path_).stem().string().c_str(), srs, type, opts.List());
  if (srs) srs->Release();
  if (!layer) fail("cannot create the layer");
  return layer;
}

void OgrDataset::add_field(OGRLayer* layer, const char* name, OGRFieldType type) {
  OGRFieldDefn field(name, type);
  if (layer->CreateField(&field) != OGRERR_NONE) fail(std::string("cannot create the field ") + name);
}

void OgrDataset::write(OGRLayer* layer, OGRFeature& feature, long long index) {
  // Without transactions a GeoPackage commits every feature: 1000x slower.
  if (driver_ == "GPKG" && index % kBatch == 0) {
    if (in_transaction_ && ds_->CommitTransaction() != OGRERR_NONE) fail("cannot commit features");
    in_transaction_ = ds_->StartTransaction() == OGRERR_NONE;
  }
  feature.SetFID(OGRNullFID);
  if (layer->CreateFeature(&feature) != OGRERR_NONE) fail("cannot write feature " + std::to_string(index));
}

void OgrDataset::commit() {
  if (in_transaction_ && ds_->CommitTransaction() != OGRERR_NONE) fail("cannot commit features");
  in_transaction_ = false;
  // Closing writes the spatial index, the shapefile header, the FlatGeobuf file: errors show up here.
  CPLErrorReset();
  GDALClose(ds_);
  ds_ = nullptr;
  const CPLErr close_err = CPLGetLastErrorType();
  if (close_err == CE_Failure || close_err == CE_Fatal) fail("cannot finish the dataset");

  const fs::path p(path_);
  const std::string main_name = p.filename().string();
  std::vector<std::string> produced;
  std::error_code ec;
  for (fs::directory_iterator it(temp_dir_, ec), end; !ec && it != end; it.increment(ec))
    produced.push_back(it->path().filename().string());
  if (ec) fail("cannot list the temporary folder " + temp_dir_ + ": " + ec.message());
  if (std::find(produced.begin(), produced.end(), main_name) == produced.end())
    fail("the " + driver_ + " driver did not produce " + main_name);
  // The old dataset's files, stale sidecars included (a .prj, a -wal the new one lacks), are swapped out
  // as one set: a failure midway puts them all back (io/output_dir.h).
  std::vector<std::string> old;
  for (const std::string& f : existing_dataset_files(path_, driver_)) old.push_back(fs::path(f).filename().string());
  std::stable_partition(produced.begin(), produced.end(), [&](const std::string& n) { return n != main_name; });
  FileSwap swap(p.parent_path().string(), temp_dir_, produced, old, main_name);
  swap.apply();  // its errors name the file
  swap.finish();
  committed_ = true;
  fs::remove_all(temp_dir_, ec);
}

}  // namespace tinopt
