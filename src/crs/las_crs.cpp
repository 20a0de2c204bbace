// LAS CRS records -> WKT. GeoTIFF keys are handed to GDAL's GeoTIFF driver inside a tiny in-memory TIFF,
// so that every key GDAL understands (user-defined projections, unit overrides, ...) is honoured.
#include "crs/las_crs.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <memory>

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "crs/gdal_util.h"

namespace tinopt {
namespace {

// tinopt's CRS form (crs.h): single-line WKT2 2019, so that CRSs from different readers compare equal.
std::string export_wkt(const OGRSpatialReference& srs) {
  char* text = nullptr;
  std::string wkt;
  const char* const options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (srs.exportToWkt(&text, options) == OGRERR_NONE && text) wkt = text;
  CPLFree(text);
  return wkt;
}

std::string wkt_from_text(const std::string& text) {
  if (text.empty()) return {};
  GdalQuiet quiet;
  OGRSpatialReference srs;
  // importFromWkt, not SetFromUserInput: a string from the file must never be taken as a file name or URL.
  if (srs.importFromWkt(text.c_str()) != OGRERR_NONE) return {};
  return export_wkt(srs);
}

// TIFF field types.
constexpr std::uint16_t kAscii = 2, kShort = 3, kLong = 4, kDouble = 12;

struct TiffEntry {
  std::uint16_t tag, type;
  std::uint32_t count;
  std::vector<unsigned char> data;  // little-endian payload
};

void put16(std::vector<unsigned char>& b, std::uint16_t v) {
  b.push_back(static_cast<unsigned char>(v));
  b.push_back(static_cast<unsigned char>(v >> 8));
}
void put32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

TiffEntry short_entry(std::uint16_t tag, const std::vector<std::uint16_t>& values) {
  TiffEntry e{tag, kShort, static_cast<std::uint32_t>(values.size()), {}};
  for (std::uint16_t v : values) put16(e.data, v);
  return e;
}
TiffEntry long_entry(std::uint16_t tag, std::uint32_t value) {
  TiffEntry e{tag, kLong, 1, {}};
  put32(e.data, value);
  return e;
}
TiffEntry double_entry(std::uint16_t tag, const std::vector<double>& values) {
  TiffEntry e{tag, kDouble, static_cast<std::uint32_t>(values.size()), {}};
  for (double v : values) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    put32(e.data, static_cast<std::uint32_t>(bits));
    put32(e.data, static_cast<std::uint32_t>(bits >> 32));
  }
  return e;
}

// A little-endian baseline TIFF: 1x1 pixel, 8-bit grey, uncompressed, one IFD holding the GeoTIFF tags.
std::vector<unsigned char> geotiff_bytes(const std::vector<std::uint16_t>& keys, const std::vector<double>& doubles,
                                         const std::string& ascii) {
  std::vector<TiffEntry> entries;
  entries.push_back(short_entry(256, {1}));  // ImageWidth
  entries.push_back(short_entry(257, {1}));  // ImageLength
  entries.push_back(short_entry(258, {8}));  // BitsPerSample
  entries.push_back(short_entry(259, {1}));  // Compression: none
  entries.push_back(short_entry(262, {1}));  // PhotometricInterpretation: min-is-black
  entries.push_back(long_entry(273, 0));     // StripOffsets, patched below
  entries.push_back(short_entry(277, {1}));  // SamplesPerPixel
  entries.push_back(short_entry(278, {1}));  // RowsPerStrip
  entries.push_back(long_entry(279, 1));     // StripByteCounts
  entries.push_back(double_entry(33550, {1.0, 1.0, 0.0}));                 // ModelPixelScale
  entries.push_back(double_entry(33922, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}));  // ModelTiepoint
  entries.push_back(short_entry(34735, keys));
  if (!doubles.empty()) entries.push_back(double_entry(34736, doubles));
  if (!ascii.empty()) {
    TiffEntry e{34737, kAscii, 0, {ascii.begin(), ascii.end()}};
    if (e.data.back() != 0) e.data.push_back(0);  // TIFF ASCII is NUL-terminated
    e.count = static_cast<std::uint32_t>(e.data.size());
    entries.push_back(std::move(e));
  }

  const std::uint32_t ifd_size = 2 + 12 * static_cast<std::uint32_t>(entries.size()) + 4;
  std::uint32_t data_at = 8 + ifd_size;
  std::vector<std::uint32_t> offsets;
  for (const TiffEntry& e : entries) {
    offsets.push_back(data_at);
    if (e.data.size() > 4) data_at += static_cast<std::uint32_t>((e.data.size() + 1) & ~std::size_t{1});
  }
  const std::uint32_t pixel_at = data_at;
  entries[5].data.clear();
  put32(entries[5].data, pixel_at);

  std::vector<unsigned char> b{'I', 'I'};
  put16(b, 42);
  put32(b, 8);
  put16(b, static_cast<std::uint16_t>(entries.size()));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const TiffEntry& e = entries[i];
    put16(b, e.tag);
    put16(b, e.type);
    put32(b, e.count);
    if (e.data.size() <= 4) {
      std::vector<unsigned char> inline_value = e.data;
      inline_value.resize(4, 0);
      b.insert(b.end(), inline_value.begin(), inline_value.end());
    } else {
      put32(b, offsets[i]);
    }
  }
  put32(b, 0);  // no next IFD
  for (const TiffEntry& e : entries) {
    if (e.data.size() <= 4) continue;
    b.insert(b.end(), e.data.begin(), e.data.end());
    if (e.data.size() % 2) b.push_back(0);  // TIFF offsets are word-aligned
  }
  b.push_back(0);  // the pixel
  return b;
}

struct GdalDatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};

// Restores a thread-local GDAL config option on scope exit.
class ScopedConfig {
 public:
  ScopedConfig(const char* key, const char* value) : key_(key) {
    const char* old = CPLGetThreadLocalConfigOption(key, nullptr);
    had_ = old != nullptr;
    if (had_) old_ = old;
    CPLSetThreadLocalConfigOption(key, value);
  }
  ~ScopedConfig() { CPLSetThreadLocalConfigOption(key_, had_ ? old_.c_str() : nullptr); }
  ScopedConfig(const ScopedConfig&) = delete;
  ScopedConfig& operator=(const ScopedConfig&) = delete;

 private:
  const char* key_;
  bool had_ = false;
  std::string old_;
};

}  // namespace

std::string crs_from_geotiff_keys(const std::vector<std::uint16_t>& keys, const std::vector<double>& doubles,
                                  const std::string& ascii) {
  if (keys.size() < 4) return {};
  gdal_register_once();
  static std::atomic<unsigned> counter{0};
  const std::string name = "/vsimem/tinopt_las_geokeys_" + std::to_string(counter++) + ".tif";
  std::vector<unsigned char> bytes = geotiff_bytes(keys, doubles, ascii);

  GdalQuiet quiet;
  VSILFILE* mem = VSIFileFromMemBuffer(name.c_str(), bytes.data(), bytes.size(), FALSE);
  if (!mem) return {};
  VSIFCloseL(mem);
  std::string wkt;
  {
    // Report a VerticalCSTypeGeoKey as a compound CRS instead of silently dropping it.
    ScopedConfig compound("GTIFF_REPORT_COMPD_CS", "YES");
    const char* const drivers[] = {"GTiff", nullptr};
    std::unique_ptr<GDALDataset, GdalDatasetCloser> ds(
        GDALDataset::Open(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, drivers));
    if (ds) {
      const OGRSpatialReference* srs = ds->GetSpatialRef();
      // GDAL answers keys it cannot use with an "unnamed" LOCAL_CS, which says nothing about the data.
      if (srs && !srs->IsEmpty() && !srs->IsLocal()) {
        OGRSpatialReference copy(*srs);
        // A vertical units key alone makes GDAL add VERT_CS["unknown"]; keep only a vertical CRS with a code.
        if (copy.IsCompound() && !copy.GetAuthorityCode("VERT_CS")) copy.StripVertical();
        wkt = export_wkt(copy);
      }
    }
  }
  VSIUnlink(name.c_str());
  return wkt;
}

std::string crs_from_epsg_geokeys(const std::vector<std::uint16_t>& keys) {
  if (keys.size() < 4) return {};
  constexpr std::uint16_t kGeographicType = 2048, kProjectedType = 3072, kVerticalType = 4096;
  constexpr std::uint16_t kUserDefined = 32767;
  int projected = 0, geographic = 0, vertical = 0;
  const std::size_t n = std::min<std::size_t>(keys[3], (keys.size() - 4) / 4);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t* k = &keys[4 + 4 * i];
    if (k[1] != 0 || k[3] == 0 || k[3] == kUserDefined) continue;  // only keys whose value is inline
    if (k[0] == kProjectedType) projected = k[3];
    if (k[0] == kGeographicType) geographic = k[3];
    if (k[0] == kVerticalType) vertical = k[3];
  }
  GdalQuiet quiet;
  OGRSpatialReference horizontal;
  const int code = projected ? projected : geographic;
  if (!code || horizontal.importFromEPSG(code) != OGRERR_NONE) return {};
  OGRSpatialReference height;
  if (vertical && height.importFromEPSG(vertical) == OGRERR_NONE) {
    OGRSpatialReference compound;
    const std::string name = std::string(horizontal.GetName() ? horizontal.GetName() : "") + " + " +
                             (height.GetName() ? height.GetName() : "");
    if (compound.SetCompoundCS(name.c_str(), &horizontal, &height) == OGRERR_NONE) return export_wkt(compound);
  }
  return export_wkt(horizontal);
}

LasCrs las_crs(const LasCrsRecords& records, bool wkt_bit) {
  LasCrs crs;
  if (records.has_wkt) {
    crs.wkt = wkt_from_text(records.wkt);
    if (!crs.wkt.empty()) {
      crs.source = "wkt";
      return crs;
    }
    crs.warnings.push_back("the OGC WKT record (LASF_Projection/2112) could not be parsed");
  } else if (wkt_bit) {
    crs.warnings.push_back("the global encoding says the CRS is WKT, but there is no WKT record");
  }
  if (records.geo_keys.empty()) {
    if (!crs.warnings.empty()) crs.warnings.push_back("no CRS could be read");
    return crs;
  }
  crs.wkt = crs_from_geotiff_keys(records.geo_keys, records.geo_doubles, records.geo_ascii);
  if (!crs.wkt.empty()) {
    crs.source = "geotiff";
    return crs;
  }
  crs.wkt = crs_from_epsg_geokeys(records.geo_keys);
  if (!crs.wkt.empty()) {
    crs.source = "geokey-epsg";
    crs.warnings.push_back("GDAL could not interpret the GeoTIFF keys; used their EPSG code only");
    return crs;
  }
  crs.warnings.push_back("the GeoTIFF keys (LASF_Projection/34735) name no CRS that GDAL knows; CRS unknown");
  return crs;
}

}  // namespace tinopt
