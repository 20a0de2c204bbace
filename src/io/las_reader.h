// Reader for ASPRS LAS 1.0–1.4 point clouds, uncompressed or LAZ (LASzip-compressed, decoded by io/laz/).
//
// Point data record formats 0–10 are read; records longer than the format's minimum (extra bytes) are
// skipped over. Coordinates are X*scale + offset in double precision. The header's bounds are reported
// but never trusted (some writers store them unscaled). The CRS comes from the OGC WKT record
// (LASF_Projection/2112, VLR or EVLR) when there is one, else from the GeoTIFF keys (34735/34736/34737),
// and is returned as WKT; a CRS that cannot be read is a warning, not an error.
//
// Filters run in this order and each dropped point is counted once, for the first filter that drops it:
// withheld flag, noise (classes 7 and 18), class list, return number.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/enum_table.h"
#include "core/point_cloud.h"
#include "core/progress.h"
#include "core/vec3.h"

namespace tinopt {

enum class LasReturns { All, First, Last };
inline constexpr auto kLasReturns = name_table<EnumName<LasReturns>>(
    "returns", {{LasReturns::All, "all"}, {LasReturns::First, "first"}, {LasReturns::Last, "last"}});
static_assert(kLasReturns.indexed());
constexpr const auto& names_of(LasReturns) { return kLasReturns; }

struct LasReadOptions {
  std::vector<int> classes;  // keep only these classes; empty = all. A noise class listed here is kept.
  LasReturns returns = LasReturns::All;  // first: return number 1; last: return number == number of returns
  bool keep_withheld = false;
  bool keep_noise = false;
};

// One variable-length record (VLR, 54-byte header) or extended VLR (EVLR, 60-byte header, LAS 1.4).
struct LasVlrInfo {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::uint64_t data_offset = 0;  // byte offset of the record's payload in the file
  std::uint64_t data_length = 0;
  std::string description;
  bool extended = false;
};

struct LasHeader {
  int version_major = 0, version_minor = 0;
  std::uint16_t file_source_id = 0;
  std::uint16_t global_encoding = 0;  // bit 4: the CRS is given as WKT
  std::string system_id, software;
  std::uint16_t header_size = 0;
  std::uint32_t point_data_offset = 0;
  int point_format = 0;     // 0–10, with the LAZ bits (6 and 7) cleared
  bool compressed = false;  // LAZ: a LAZ bit in the format byte or a "laszip encoded" VLR
  std::uint16_t record_length = 0;
  std::uint64_t point_count = 0;  // the one the reader uses (64-bit field for 1.4, see read_las_header)
  std::uint32_t legacy_point_count = 0;
  std::array<std::uint64_t, 15> points_by_return{};
  Vec3 scale, offset, min, max;  // min/max as stored in the header, unchecked
  std::uint64_t evlr_start = 0;  // LAS 1.4 only
  std::uint32_t evlr_count = 0;
  std::vector<LasVlrInfo> vlrs;  // VLRs, then EVLRs
  std::uint64_t file_size = 0;
};

struct LasReadStats {
  LasHeader header;
  std::uint64_t records = 0;  // point records in the file
  std::uint64_t points = 0;   // points kept
  std::uint64_t dropped_withheld = 0, dropped_noise = 0, dropped_class = 0, dropped_returns = 0;
  std::string crs;                    // WKT, empty when unknown
  std::vector<std::string> warnings;  // e.g. a CRS record that could not be interpreted
};

// Minimum record length of each point data format 0–10.
int las_min_record_length(int point_format);

// Reads and checks the header and the (E)VLR directory. Throws Error naming the file and the byte offset
// or field for every inconsistency (bad signature, sizes and offsets outside the file, too many points
// for the file, VLRs running into the point data, ...). Does not refuse LAZ: `compressed` says so.
// Point count: LAS 1.4 files use the 64-bit count unless it is 0 and the legacy 32-bit one is not.
LasHeader read_las_header(const std::string& path);

// Reads the points that pass the filters, streaming the file in blocks of a few MiB (LAZ: chunk by chunk,
// two chunks at a time on two threads, each decoded chunk going through the same record parsing).
// Throws Error for corrupt or unsupported LAZ (naming the byte offset and the problem).
// With `runs`, the points go there in runs as they are decoded (core/point_cloud.h), and the cloud returned
// holds only the last ones; stats count them all.
PointCloud read_las_points(const std::string& path, const LasReadOptions& options = {},
                           LasReadStats* stats = nullptr, const ProgressFn& progress = {}, const PointRunFn& runs = {});

// "2,9" -> {2, 9} (each 0–255); throws Error on anything else.
std::vector<int> parse_class_list(const std::string& spec);

}  // namespace tinopt
