#include "io/geotiff_writer.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_priv.h>

#include <climits>

#include "io/atomic_file.h"
#include "core/error.h"
#include "crs/gdal_util.h"
#include "io/path_util.h"

namespace tinopt {

void check_geotiff_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  for (const char* e : kGeoTiffExtensions)
    if (ext == e) return;
  throw Error(path + ": the raster output must be a GeoTIFF (" + kGeoTiffExtensions[0] + " or " +
              kGeoTiffExtensions[1] + ")");
}

struct GeoTiffWriter::Impl {
  AtomicFile file;
  GDALDataset* ds = nullptr;
  std::size_t width = 0, height = 0;

  Impl(const std::string& path, bool overwrite) : file(path, overwrite) {}
  ~Impl() {
    if (ds) {
      GdalQuiet quiet;
      GDALClose(ds);
    }
  }
  [[noreturn]] void fail(const std::string& what) const { throw Error(file.path() + ": " + what + GdalQuiet::last_message()); }
};

GeoTiffWriter::GeoTiffWriter(const std::string& path, std::size_t width, std::size_t height,
                             const std::array<double, 6>& geotransform, const GeoTiffOptions& options)
    : impl_(std::make_unique<Impl>(path, options.overwrite)) {
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  if (width == 0 || height == 0 || width > INT_MAX || height > INT_MAX)
    throw Error(path + ": cannot write a GeoTIFF of " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
  gdal_register_once();
  GdalQuiet quiet;
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw Error(path + ": GDAL has no GTiff driver");
  CPLStringList create;
  create.SetNameValue("TILED", "YES");
  create.SetNameValue("BLOCKXSIZE", "256");
  create.SetNameValue("BLOCKYSIZE", "256");
  create.SetNameValue("COMPRESS", "DEFLATE");
  create.SetNameValue("PREDICTOR", "3");  // floating-point differencing: terrain compresses about twice as well
  create.SetNameValue("BIGTIFF", "IF_SAFER");
  // The GTiff driver goes by the options, not the name's extension, so the temporary name is fine.
  m.ds = driver->Create(m.file.temp_path().c_str(), static_cast<int>(width), static_cast<int>(height), 1, GDT_Float32,
                        create.List());
  if (!m.ds) m.fail("cannot create the GeoTIFF " + m.file.temp_path());
  double gt[6];
  std::copy(geotransform.begin(), geotransform.end(), gt);
  if (m.ds->SetGeoTransform(gt) != CE_None) m.fail("cannot set the geotransform");
  m.ds->SetMetadataItem(GDALMD_AREA_OR_POINT, GDALMD_AOP_AREA);
  if (!options.crs.empty()) {
    // GDAL parses the text the way SetFromUserInput does, limited to CRS definitions (no file names or URLs).
    if (m.ds->SetProjection(options.crs.c_str()) != CE_None) m.fail("cannot use the TIN's CRS for the GeoTIFF");
  }
  if (m.ds->GetRasterBand(1)->SetNoDataValue(options.nodata) != CE_None) m.fail("cannot set the nodata value");
}

GeoTiffWriter::~GeoTiffWriter() = default;

void GeoTiffWriter::write_rows(std::size_t row0, std::size_t rows, const float* values) {
  Impl& m = *impl_;
  if (!m.ds) throw Error(m.file.path() + ": GeoTIFF already closed");
  if (rows == 0) return;
  if (row0 + rows > m.height) throw Error(m.file.path() + ": rows past the end of the raster");
  GdalQuiet quiet;
  const CPLErr e = m.ds->GetRasterBand(1)->RasterIO(GF_Write, 0, static_cast<int>(row0), static_cast<int>(m.width),
                                                    static_cast<int>(rows), const_cast<float*>(values),
                                                    static_cast<int>(m.width), static_cast<int>(rows), GDT_Float32, 0, 0,
                                                    nullptr);
  if (e != CE_None) m.fail("write failed at row " + std::to_string(row0) + " (disk full?)");
}

void GeoTiffWriter::commit() {
  Impl& m = *impl_;
  if (!m.ds) throw Error(m.file.path() + ": GeoTIFF already closed");
  GdalQuiet quiet;
  CPLErrorReset();
  GDALClose(m.ds);  // writes the last tiles; a failure there (full disk) only shows as the last error
  m.ds = nullptr;
  if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal) m.fail("write failed (disk full?)");
  m.file.commit();
}

}  // namespace tinopt
