#include "io/ogr_dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* const kShapeSidecars[] = {".shp", ".shx", ".dbf", ".prj", ".cpg", ".qix", ".sbn", ".sbx", ".shp.xml", ".qpj"};
constexpr long long kBatch = 100000;  // features per GeoPackage transaction

}  // namespace

std::vector<std::string> existing_dataset_files(const std::string& path, const std::string& driver) {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path p(path);
  if (driver == "ESRI Shapefile") {
    // The same stem with any sidecar extension in any case: GDAL would pick up a stray STEM.PRJ too.
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    const std::string stem = p.stem().string();
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
      const std::string rest = lower(name.substr(stem.size()));
      if (std::find(std::begin(kShapeSidecars), std::end(kShapeSidecars), rest) != std::end(kShapeSidecars))
        out.push_back((p.parent_path() / name).string());
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  std::vector<std::string> candidates{path};
  if (driver == "GPKG")
    for (const char* s : {"-wal", "-shm", "-journal"}) candidates.push_back(path + s);
  for (const std::string& c : candidates)
    if (fs::exists(c, ec)) out.push_back(c);
  return out;
}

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
  const std::string inner = (fs::path(temp_dir_) / p.filename()).string();
  // A fresh file nobody else reads: no fsync per transaction, and a page cache big enough for the R-tree.
  CPLSetThreadLocalConfigOption("OGR_SQLITE_SYNCHRONOUS", "OFF");
  CPLSetThreadLocalConfigOption("OGR_SQLITE_CACHE", "512");
  ds_ = drv->Create(inner.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  CPLSetThreadLocalConfigOption("OGR_SQLITE_SYNCHRONOUS", nullptr);
  CPLSetThreadLocalConfigOption("OGR_SQLITE_CACHE", nullptr);
  if (!ds_) {
    fs::remove_all(temp_dir_, ec);
    throw Error(path_ + ": cannot create the " + driver_ + " dataset" + GdalQuiet::last_message());
  }
}

OgrDataset::~OgrDataset() {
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
  // Sidecars of the old dataset that the new one lacks would be read with it (a stale .prj, a -wal).
  for (const std::string& old : existing_dataset_files(path_, driver_)) {
    const std::string name = fs::path(old).filename().string();
    if (std::find(produced.begin(), produced.end(), name) == produced.end() && !fs::remove(old, ec))
      fail("cannot remove the old " + old + ": " + ec.message());
  }
  std::stable_partition(produced.begin(), produced.end(), [&](const std::string& n) { return n != main_name; });
  for (const std::string& name : produced) {
    fs::rename(fs::path(temp_dir_) / name, p.parent_path() / name, ec);
    if (ec) fail("cannot move " + name + " into place: " + ec.message());
  }
  committed_ = true;
  fs::remove_all(temp_dir_, ec);
}

}  // namespace tinopt
