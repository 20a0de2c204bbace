// The CRS of a LAS file from its LASF_Projection records, as single-line WKT2 2019 (tinopt's form, see crs.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tinopt {

// The raw payloads of the LASF_Projection records found in a file (first of each kind).
struct LasCrsRecords {
  bool has_wkt = false;
  std::string wkt;                       // record 2112, trailing NULs removed
  std::vector<std::uint16_t> geo_keys;   // record 34735: GeoKeyDirectoryTag
  std::vector<double> geo_doubles;       // record 34736: GeoDoubleParamsTag
  std::string geo_ascii;                 // record 34737: GeoAsciiParamsTag
};

struct LasCrs {
  std::string wkt;      // empty when unknown
  std::string source;   // "wkt", "geotiff", "geokey-epsg" or "" (none)
  std::vector<std::string> warnings;
};

// WKT first (the WKT record wins over GeoTIFF keys whenever both exist; a set WKT bit without a WKT
// record is a warning), then the GeoTIFF keys, interpreted by GDAL's GeoTIFF driver from a 1x1 TIFF built in
// /vsimem, then a plain EPSG look-up of ProjectedCSType / GeographicType (+ VerticalCSType as compound).
LasCrs las_crs(const LasCrsRecords& records, bool wkt_bit);

// The two GeoKey interpretations, exposed for tests; both return "" when they cannot make a CRS.
std::string crs_from_geotiff_keys(const std::vector<std::uint16_t>& keys, const std::vector<double>& doubles,
                                  const std::string& ascii);
std::string crs_from_epsg_geokeys(const std::vector<std::uint16_t>& keys);

}  // namespace tinopt
