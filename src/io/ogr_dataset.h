// An OGR dataset that is complete or absent: it is created, with its final file name, in a temporary
// folder inside the target folder, and commit() renames every file it produced (.shp .shx .dbf .prj .cpg,
// or the one .gpkg ...) into place, the main file last. Only vector_writer.cpp includes this (GDAL types).
#pragma once
#include <ogrsf_frmts.h>

#include <memory>
#include <string>
#include <vector>

#include "crs/gdal_util.h"
#include "io/cleanup.h"
#include "io/output_dir.h"  // existing_dataset_files

namespace tinopt {

// Throws Error when any file of the dataset exists and overwrite is false, or the folder is missing.
void check_dataset_path(const std::string& path, const std::string& driver, bool overwrite);

class OgrDataset {
 public:
  OgrDataset(std::string path, std::string driver, bool overwrite);  // checks the path, creates the dataset
  ~OgrDataset();  // unless commit() succeeded: closes the dataset and removes every temporary file
  OgrDataset(const OgrDataset&) = delete;
  OgrDataset& operator=(const OgrDataset&) = delete;

  GDALDataset& dataset() { return *ds_; }
  const std::string& path() const { return path_; }
  const std::string& driver() const { return driver_; }

  // A layer named after the file stem; crs is anything SetFromUserInput accepts (WKT), "" for none.
  OGRLayer* create_layer(OGRwkbGeometryType type, const std::string& crs, const std::vector<std::string>& options = {});
  void add_field(OGRLayer* layer, const char* name, OGRFieldType type);  // throws Error naming the field

  // Writes one feature (FID assigned by the driver); batches features into transactions where the driver
  // has them (GeoPackage), committing every `batch`.
  void write(OGRLayer* layer, OGRFeature& feature, long long index);

  void commit();  // closes the dataset, moves its files into place, removes stale sidecars (with overwrite)

 private:
  [[noreturn]] void fail(const std::string& what) const;

  GdalQuiet quiet_;  // GDAL's messages go into the Error thrown, not onto stderr
  std::string path_, driver_, temp_dir_;
  bool overwrite_ = false;
  GDALDataset* ds_ = nullptr;
  bool in_transaction_ = false;
  bool committed_ = false;
  bool current_date_set_ = false;  // OGR_CURRENT_DATE set by us, for this thread
  std::unique_ptr<CleanupOnSignal> cleanup_;  // Ctrl-C removes temp_dir_
};

}  // namespace tinopt
