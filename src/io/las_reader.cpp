// LAS reader: header and (E)VLR directory checked field by field, then the point records streamed in blocks.
#include "io/las_reader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/huge_pages.h"
#include "core/number_list.h"
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_vlr.h"
#include "crs/las_crs.h"

namespace tinopt {
namespace {

static_assert(std::endian::native == std::endian::little, "the LAS decoder assumes a little-endian host");

constexpr std::size_t kBlockBytes = std::size_t{4} << 20;  // big reads amortise syscalls, small enough to stay in cache
constexpr std::uint64_t kMaxCrsRecord = std::uint64_t{16} << 20;  // a larger "CRS" EVLR is not a CRS
constexpr std::size_t kVlrHeader = 54, kEvlrHeader = 60;
constexpr std::size_t kHeaderBase = 227;  // LAS 1.0–1.2 header; 1.3 adds 8 bytes, 1.4 another 140
constexpr int kMinRecordLength[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr int kLowNoise = 7, kHighNoise = 18;

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::string fixed_string(const unsigned char* p, std::size_t n) {
  const auto* c = reinterpret_cast<const char*>(p);
  return std::string(c, std::find(c, c + n, '\0'));
}

std::string num(std::uint64_t v) { return std::to_string(v); }

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// A LAS file opened for reading, with its size and positioned reads that report truncation precisely.
class LasFile {
 public:
  explicit LasFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "rb")) {
    if (!file_) throw Error(path + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(::fileno(file_.get()), &st) != 0) throw Error(path + ": cannot stat: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) throw Error(path + ": not a regular file");
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }
  int fd() const { return ::fileno(file_.get()); }

  void seek(std::uint64_t offset) {
    if (::fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0)
      throw Error(path_ + ": cannot seek to byte " + num(offset) + ": " + std::strerror(errno));
  }
  // Reads exactly n bytes at the current position; `what` names the data for the truncation message.
  void read(void* buf, std::size_t n, std::uint64_t offset, const std::string& what) {
    const std::size_t got = std::fread(buf, 1, n, file_.get());
    if (got == n) return;
    if (std::ferror(file_.get())) throw Error(path_ + ": cannot read at byte " + num(offset) + ": " + std::strerror(errno));
    throw Error(path_ + ": truncated file: it ends at byte " + num(offset + got) + " inside " + what);
  }
  void read_at(std::uint64_t offset, void* buf, std::size_t n, const std::string& what) {
    seek(offset);
    read(buf, n, offset, what);
  }

 private:
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::uint64_t size_ = 0;
};

// The LAZ decoder's view of the file: positioned reads (pread), safe from its second thread.
class LazSource final : public laz::ByteSource {
 public:
  explicit LazSource(const LasFile& file) : file_(file) {}
  std::uint64_t size() const override { return file_.size(); }
  void read_at(std::uint64_t offset, void* buffer, std::size_t n, const std::string& what) const override {
    auto* out = static_cast<char*>(buffer);
    for (std::size_t got = 0; got < n;) {
      const ssize_t r = ::pread(file_.fd(), out + got, n - got, static_cast<off_t>(offset + got));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) throw Error(file_.path() + ": cannot read at byte " + num(offset + got) + ": " + std::strerror(errno));
      if (r == 0) throw Error(file_.path() + ": truncated file: it ends at byte " + num(offset + got) + " inside " + what);
      got += static_cast<std::size_t>(r);
    }
  }

 private:
  const LasFile& file_;
};

// Decodes the LAZ point records chunk by chunk; `sink` sees them exactly as uncompressed records.
void read_laz_records(const LasFile& file, const LasHeader& h,
                      const std::function<void(std::uint64_t, const std::uint8_t*, std::size_t)>& sink) {
  const std::string& path = file.path();
  const LasVlrInfo* info = nullptr;
  for (const LasVlrInfo& v : h.vlrs)
    if (!v.extended && v.user_id == laz::kLazVlrUserId && v.record_id == laz::kLazVlrRecordId) info = &v;
  if (!info)
    throw Error(path + ": the point format byte (byte 104) says LAZ (compressed) but there is no 'laszip encoded'/22204 VLR "
                "describing the compression");
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(info->data_length));
  const LazSource source(file);
  source.read_at(info->data_offset, payload.data(), payload.size(), "the laszip VLR");
  const laz::LazVlr vlr = laz::parse_laz_vlr(path, payload.data(), payload.size(), info->data_offset, h.record_length);
  const std::uint64_t points_end = h.version_minor >= 4 && h.evlr_count > 0 ? h.evlr_start : h.file_size;
  const int threads = std::thread::hardware_concurrency() >= 2 ? 2 : 1;
  laz::decode_laz_points(path, source, vlr, h.point_data_offset, points_end, h.point_count, h.record_length, threads, sink);
}

// The public header block's fields by byte offset (ASPRS LAS 1.4 R15, Table 3). 1.3 adds the waveform
// start at 227 (a 235-byte header), 1.4 the EVLR and 64-bit count fields from 235 (375 bytes).
namespace at {
constexpr std::size_t kSignature = 0, kFileSourceId = 4, kGlobalEncoding = 6, kVersionMajor = 24, kVersionMinor = 25,
                      kSystemId = 26, kSoftware = 58, kHeaderSize = 94, kPointDataOffset = 96, kVlrCount = 100,
                      kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107, kLegacyByReturn = 111, kScale = 131,
                      kOffset = 155, kBounds = 179, kEvlrStart = 235, kEvlrCount = 243, kPointCount = 247,
                      kByReturn = 255;
constexpr std::size_t kHeader13 = 235, kHeader14 = 375;
// (E)VLR headers: reserved u16, user id char[16], record id u16, then the payload length (u16 in a VLR,
// u64 in an EVLR) and a description char[32].
constexpr std::size_t kUserId = 2, kRecordId = 18, kLength = 20, kVlrDescription = 22, kEvlrDescription = 28;
}  // namespace at

std::string field(std::size_t offset) { return "field at byte " + num(offset); }

// The fixed part of the header, checked field by field. Returns the VLR count; `count_field` names the
// point count field the header's count came from.
std::uint32_t parse_fixed_header(const std::string& path, std::uint64_t size, const unsigned char* b, std::size_t have,
                                 LasHeader& h, std::string& count_field) {
  if (have < 4 || std::memcmp(b + at::kSignature, "LASF", 4) != 0)
    throw Error(path + ": not a LAS file: bad signature at byte 0 ('" +
                printable(std::string(reinterpret_cast<const char*>(b), std::min<std::size_t>(have, 4))) +
                "', expected 'LASF')");
  if (size < kHeaderBase)
    throw Error(path + ": truncated file: it has " + num(size) + " bytes, less than the " + num(kHeaderBase) +
                "-byte LAS header");
  h.file_source_id = get<std::uint16_t>(b + at::kFileSourceId);
  h.global_encoding = get<std::uint16_t>(b + at::kGlobalEncoding);
  h.version_major = b[at::kVersionMajor];
  h.version_minor = b[at::kVersionMinor];
  const std::string version = num(b[at::kVersionMajor]) + "." + num(b[at::kVersionMinor]);
  if (h.version_major != 1 || h.version_minor > 4)
    throw Error(path + ": unsupported LAS version " + version + " (bytes 24-25); supported are 1.0 to 1.4");
  h.system_id = fixed_string(b + at::kSystemId, 32);
  h.software = fixed_string(b + at::kSoftware, 32);
  h.header_size = get<std::uint16_t>(b + at::kHeaderSize);
  const std::size_t min_header = h.version_minor >= 4 ? at::kHeader14 : h.version_minor == 3 ? at::kHeader13 : kHeaderBase;
  if (h.header_size < min_header)
    throw Error(path + ": header size " + num(h.header_size) + " (" + field(at::kHeaderSize) + ") is too small for LAS " +
                version + ", which needs at least " + num(min_header) + " bytes");
  if (h.header_size > size)
    throw Error(path + ": header size " + num(h.header_size) + " (" + field(at::kHeaderSize) +
                ") is larger than the file (" + num(size) + " bytes)");
  h.point_data_offset = get<std::uint32_t>(b + at::kPointDataOffset);
  if (h.point_data_offset < h.header_size)
    throw Error(path + ": offset to point data " + num(h.point_data_offset) + " (" + field(at::kPointDataOffset) +
                ") is before the end of the " + num(h.header_size) + "-byte header");
  if (h.point_data_offset > size)
    throw Error(path + ": offset to point data " + num(h.point_data_offset) + " (" + field(at::kPointDataOffset) +
                ") is beyond the end of the file (" + num(size) + " bytes)");
  const std::uint32_t vlr_count = get<std::uint32_t>(b + at::kVlrCount);
  const int format_byte = b[at::kPointFormat];
  h.compressed = (format_byte & 0xC0) != 0;  // LASzip sets bit 7 (and some writers bit 6)
  h.point_format = format_byte & 0x3F;
  if (h.point_format > 10)
    throw Error(path + ": unknown point data format " + num(static_cast<std::uint64_t>(h.point_format)) + " (" +
                field(at::kPointFormat) + "); LAS 1.4 defines formats 0 to 10");
  h.record_length = get<std::uint16_t>(b + at::kRecordLength);
  const int min_length = kMinRecordLength[h.point_format];
  if (h.record_length < min_length)
    throw Error(path + ": point record length " + num(h.record_length) + " (" + field(at::kRecordLength) +
                ") is too short for point format " + num(static_cast<std::uint64_t>(h.point_format)) +
                ", which needs at least " + num(static_cast<std::uint64_t>(min_length)) + " bytes");
  h.legacy_point_count = get<std::uint32_t>(b + at::kLegacyCount);
  for (int i = 0; i < 5; ++i) h.points_by_return[i] = get<std::uint32_t>(b + at::kLegacyByReturn + 4 * i);
  auto xyz = [&](std::size_t first, std::size_t stride) {
    return Vec3{get<double>(b + first), get<double>(b + first + stride), get<double>(b + first + 2 * stride)};
  };
  h.scale = xyz(at::kScale, 8);
  h.offset = xyz(at::kOffset, 8);
  h.max = xyz(at::kBounds, 16);  // max x, min x, max y, min y, max z, min z
  h.min = xyz(at::kBounds + 8, 16);
  h.point_count = h.legacy_point_count;
  count_field = field(at::kLegacyCount);
  if (h.version_minor >= 4) {
    h.evlr_start = get<std::uint64_t>(b + at::kEvlrStart);
    h.evlr_count = get<std::uint32_t>(b + at::kEvlrCount);
    const std::uint64_t count64 = get<std::uint64_t>(b + at::kPointCount);
    // The 64-bit count is authoritative in 1.4; a zero there beside a legacy count is a writer that forgot it.
    if (count64 != 0 || h.legacy_point_count == 0) {
      h.point_count = count64;
      count_field = field(at::kPointCount);
    }
    for (int i = 0; i < 15; ++i) h.points_by_return[i] = get<std::uint64_t>(b + at::kByReturn + 8 * i);
  }
  // X * scale + offset must be a finite number for every int32 X, so no point comes out NaN or infinite.
  const auto finite_coordinates = [](double scale, double offset) {
    return scale != 0 && std::isfinite(std::abs(scale) * 2147483648.0 + std::abs(offset));
  };
  if (!finite_coordinates(h.scale.x, h.offset.x) || !finite_coordinates(h.scale.y, h.offset.y) ||
      !finite_coordinates(h.scale.z, h.offset.z))
    throw Error(path + ": scale factor of zero, or scale and offset not finite or too large for finite coordinates "
                       "(fields at bytes 131-178)");
  return vlr_count;
}

// VLRs: packed from the end of the header up to (at most) the start of the point data.
void read_vlrs(LasFile& file, std::uint32_t vlr_count, LasHeader& h) {
  const std::string& path = file.path();
  std::uint64_t pos = h.header_size;
  for (std::uint32_t i = 0; i < vlr_count; ++i) {
    const std::string name = "VLR " + num(i + 1) + " of " + num(vlr_count);
    if (pos + kVlrHeader > h.point_data_offset)
      throw Error(path + ": " + name + " at byte " + num(pos) + " runs past the start of the point data at byte " +
                  num(h.point_data_offset) + " (its 54-byte header does not fit; is the VLR count at byte 100 wrong?)");
    unsigned char v[kVlrHeader];
    file.read_at(pos, v, kVlrHeader, name);
    LasVlrInfo info;
    info.user_id = fixed_string(v + at::kUserId, 16);
    info.record_id = get<std::uint16_t>(v + at::kRecordId);
    info.data_length = get<std::uint16_t>(v + at::kLength);
    info.description = fixed_string(v + at::kVlrDescription, 32);
    info.data_offset = pos + kVlrHeader;
    if (info.data_offset + info.data_length > h.point_data_offset)
      throw Error(path + ": " + name + " ('" + printable(info.user_id) + "'/" + num(info.record_id) + ") at byte " +
                  num(pos) + " runs past the start of the point data at byte " + num(h.point_data_offset) +
                  " (it ends at byte " + num(info.data_offset + info.data_length) + ")");
    pos = info.data_offset + info.data_length;
    if (info.user_id == "laszip encoded" && info.record_id == 22204) h.compressed = true;
    h.vlrs.push_back(std::move(info));
  }
}

// EVLRs (1.4): from `start of first EVLR` on. Returns where the point records end: the first EVLR, or
// the end of the file.
std::uint64_t read_evlrs(LasFile& file, LasHeader& h) {
  const std::string& path = file.path();
  const std::uint64_t size = file.size();
  if (h.version_minor < 4 || h.evlr_count == 0) return size;
  if (h.evlr_start < h.point_data_offset)
    throw Error(path + ": start of first EVLR " + num(h.evlr_start) + " (" + field(at::kEvlrStart) +
                ") is before the point data at byte " + num(h.point_data_offset));
  if (h.evlr_start > size)
    throw Error(path + ": truncated file: start of first EVLR " + num(h.evlr_start) + " (" + field(at::kEvlrStart) +
                ") is beyond the end of the file (" + num(size) + " bytes)");
  std::uint64_t pos = h.evlr_start;
  for (std::uint32_t i = 0; i < h.evlr_count; ++i) {
    const std::string name = "EVLR " + num(i + 1) + " of " + num(h.evlr_count);
    unsigned char v[kEvlrHeader];
    if (pos + kEvlrHeader > size)
      throw Error(path + ": truncated file: " + name + " at byte " + num(pos) + " does not fit before the end of the file (" +
                  num(size) + " bytes)");
    file.read_at(pos, v, kEvlrHeader, name);
    LasVlrInfo info;
    info.extended = true;
    info.user_id = fixed_string(v + at::kUserId, 16);
    info.record_id = get<std::uint16_t>(v + at::kRecordId);
    info.data_length = get<std::uint64_t>(v + at::kLength);
    info.description = fixed_string(v + at::kEvlrDescription, 32);
    info.data_offset = pos + kEvlrHeader;
    if (info.data_length > size - info.data_offset)
      throw Error(path + ": truncated file: " + name + " ('" + printable(info.user_id) + "'/" + num(info.record_id) +
                  ") at byte " + num(pos) + " claims " + num(info.data_length) + " bytes, past the end of the file (" +
                  num(size) + " bytes)");
    pos = info.data_offset + info.data_length;
    h.vlrs.push_back(std::move(info));
  }
  return h.evlr_start;
}

LasHeader parse_header(LasFile& file) {
  const std::string& path = file.path();
  const std::uint64_t size = file.size();
  LasHeader h;
  h.file_size = size;
  unsigned char b[at::kHeader14] = {};
  const std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof b));
  file.read_at(0, b, have, "the header");
  std::string count_field;
  const std::uint32_t vlr_count = parse_fixed_header(path, size, b, have, h, count_field);
  read_vlrs(file, vlr_count, h);
  const std::uint64_t points_end = read_evlrs(file, h);
  // A compressed file's records are smaller than the header says, so the count cannot be checked.
  if (!h.compressed) {
    const std::uint64_t room = points_end - h.point_data_offset;
    const std::uint64_t fit = room / h.record_length;
    if (h.point_count > fit)
      throw Error(path + ": header says " + num(h.point_count) + " point records (" + count_field + "), but the " +
                  num(room) + " bytes from the point data at byte " + num(h.point_data_offset) + " to " +
                  (points_end == size ? std::string("the end of the file") : "the first EVLR") + " hold only " + num(fit) +
                  " records of " + num(h.record_length) + " bytes");
  }
  return h;
}

// The whole elements of a record's bytes (the host is little-endian, like LAS); an empty record gives none,
// without handing memcpy the null pointer of an empty vector.
template <class T>
void copy_elements(const std::string& data, std::vector<T>& out) {
  out.resize(data.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), data.data(), out.size() * sizeof(T));
}

LasCrsRecords crs_records(LasFile& file, const LasHeader& h, std::vector<std::string>& warnings) {
  LasCrsRecords r;
  bool have_keys = false, have_doubles = false, have_ascii = false;
  for (const LasVlrInfo& v : h.vlrs) {
    if (v.user_id != "LASF_Projection") continue;
    const bool wanted = (v.record_id == 2112 && !r.has_wkt) || (v.record_id == 34735 && !have_keys) ||
                        (v.record_id == 34736 && !have_doubles) || (v.record_id == 34737 && !have_ascii);
    if (!wanted) continue;
    if (v.data_length > kMaxCrsRecord) {
      warnings.push_back("LASF_Projection/" + num(v.record_id) + " record of " + num(v.data_length) + " bytes ignored");
      continue;
    }
    std::string data(static_cast<std::size_t>(v.data_length), '\0');
    file.read_at(v.data_offset, data.data(), data.size(), "LASF_Projection/" + num(v.record_id));
    switch (v.record_id) {
      case 2112:
        r.has_wkt = true;
        r.wkt = data.substr(0, data.find('\0'));
        break;
      case 34735:
        have_keys = true;
        copy_elements(data, r.geo_keys);
        break;
      case 34736:
        have_doubles = true;
        copy_elements(data, r.geo_doubles);
        break;
      default:
        have_ascii = true;
        r.geo_ascii = data;
        break;
    }
  }
  return r;
}

// What to do with a point of a given class: keep, or drop and count it as noise or as "class".
enum Action : unsigned char { kKeep, kDropNoise, kDropClass };

struct Filter {
  std::array<Action, 256> by_class{};
  bool keep_withheld = false;
  LasReturns returns = LasReturns::All;
};

Filter make_filter(const LasReadOptions& o) {
  Filter f;
  f.keep_withheld = o.keep_withheld;
  f.returns = o.returns;
  std::array<bool, 256> listed{};
  for (int c : o.classes)
    if (c >= 0 && c < 256) listed[c] = true;
  for (int c = 0; c < 256; ++c) {
    const bool noise = c == kLowNoise || c == kHighNoise;
    if (noise && !o.keep_noise && !listed[c])
      f.by_class[c] = kDropNoise;
    else if (!o.classes.empty() && !listed[c])
      f.by_class[c] = kDropClass;
  }
  return f;
}

struct Counts {
  std::uint64_t withheld = 0, noise = 0, cls = 0, returns = 0;
};

// Formats 0–5 pack 3-bit return fields and a 5-bit class with the withheld flag in bit 7; formats 6–10
// have 4-bit return fields, the withheld flag in bit 2 of the flags byte and a full class byte.
template <bool Extended>
void decode(const unsigned char* p, std::size_t n, std::size_t length, const LasHeader& h, const Filter& f,
            std::vector<Vec3>& out, Counts& counts) {
  const double sx = h.scale.x, sy = h.scale.y, sz = h.scale.z;
  const double ox = h.offset.x, oy = h.offset.y, oz = h.offset.z;
  for (std::size_t i = 0; i < n; ++i, p += length) {
    const unsigned returns = p[14];
    unsigned cls, ret, of;
    bool withheld;
    if constexpr (Extended) {
      ret = returns & 15u;
      of = returns >> 4;
      withheld = (p[15] & 4u) != 0;
      cls = p[16];
    } else {
      ret = returns & 7u;
      of = (returns >> 3) & 7u;
      withheld = (p[15] & 128u) != 0;
      cls = p[15] & 31u;
    }
    if (withheld && !f.keep_withheld) {
      ++counts.withheld;
      continue;
    }
    const Action action = f.by_class[cls];
    if (action != kKeep) {
      ++(action == kDropNoise ? counts.noise : counts.cls);
      continue;
    }
    // A return number or count of 0 (unset by some writers) is taken as a single return.
    if ((f.returns == LasReturns::First && ret > 1) || (f.returns == LasReturns::Last && ret < of)) {
      ++counts.returns;
      continue;
    }
    out.push_back({static_cast<double>(get<std::int32_t>(p)) * sx + ox,
                   static_cast<double>(get<std::int32_t>(p + 4)) * sy + oy,
                   static_cast<double>(get<std::int32_t>(p + 8)) * sz + oz});
  }
}

}  // namespace

int las_min_record_length(int point_format) {
  return point_format >= 0 && point_format <= 10 ? kMinRecordLength[point_format] : 0;
}

LasHeader read_las_header(const std::string& path) {
  LasFile file(path);
  return parse_header(file);
}

PointCloud read_las_points(const std::string& path, const LasReadOptions& options, LasReadStats* stats,
                           const ProgressFn& progress, const PointRunFn& runs) {
  LasFile file(path);
  const LasHeader h = parse_header(file);

  std::vector<std::string> warnings;
  const LasCrs crs = las_crs(crs_records(file, h, warnings), (h.global_encoding & 16u) != 0);
  for (const std::string& w : crs.warnings) warnings.push_back(w);

  PointCloud cloud;
  cloud.crs = crs.wkt;
  // A LAZ count cannot be checked against the file (its records are compressed): reserve at most one point per
  // compressed byte, so a lying header costs no allocation; the vector grows if the data really holds more.
  // In runs, a run and the block or chunk that ends it.
  cloud.points.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(
      h.compressed ? std::min(h.point_count, h.file_size - h.point_data_offset) : h.point_count,
      runs ? 2 * kPointRun : UINT64_MAX)));
  // Faulted in 4 KiB at a time, this array cost more than decoding the file (2 s against 0.4 s for 10 M
  // points on the project's VM). The CLI advises every large array anyway (apps/main.cpp); a library caller may not.
  advise_huge_pages(cloud.points.data(), cloud.points.capacity() * sizeof(Vec3));
  const Filter filter = make_filter(options);
  Counts counts;
  std::size_t handed = 0;  // points already given to the runs
  auto hand_over = [&] { hand_over_run(cloud, runs, handed); };
  const std::size_t length = h.record_length;
  const bool extended = h.point_format >= 6;
  if (h.compressed) {
    read_laz_records(file, h, [&](std::uint64_t first, const std::uint8_t* records, std::size_t n) {
      if (extended)
        decode<true>(records, n, length, h, filter, cloud.points, counts);
      else
        decode<false>(records, n, length, h, filter, cloud.points, counts);
      hand_over();
      if (progress) progress(static_cast<double>(first + n) / static_cast<double>(h.point_count));
    });
  }
  // A block of a few MiB, or less when the file has fewer records (small files, and every fuzz input).
  const std::size_t block_records = static_cast<std::size_t>(
      std::clamp<std::uint64_t>(h.point_count, 1, std::max<std::size_t>(1, kBlockBytes / length)));
  // LAZ records are all decoded above, so the loop over uncompressed blocks starts past the end.
  std::vector<unsigned char> buffer(h.compressed ? 0 : block_records * length);
  if (!h.compressed) file.seek(h.point_data_offset);
  for (std::uint64_t done = h.compressed ? h.point_count : 0; done < h.point_count;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(block_records, h.point_count - done));
    const std::uint64_t at = h.point_data_offset + done * length;
    file.read(buffer.data(), n * length, at, "point record " + num(done + 1) + " of " + num(h.point_count));
    if (extended)
      decode<true>(buffer.data(), n, length, h, filter, cloud.points, counts);
    else
      decode<false>(buffer.data(), n, length, h, filter, cloud.points, counts);
    hand_over();
    done += n;
    if (progress) progress(static_cast<double>(done) / static_cast<double>(h.point_count));
  }
  if (progress) progress(1.0);

  if (stats) {
    stats->header = h;
    stats->records = h.point_count;
    stats->points = handed + cloud.points.size();
    stats->dropped_withheld = counts.withheld;
    stats->dropped_noise = counts.noise;
    stats->dropped_class = counts.cls;
    stats->dropped_returns = counts.returns;
    stats->crs = cloud.crs;
    stats->warnings = std::move(warnings);
  }
  return cloud;
}

std::vector<int> parse_class_list(const std::string& spec) {
  const std::vector<long long> list = parse_integer_list(spec, "--classes", 0, 255, 0, "2,9");
  return std::vector<int>(list.begin(), list.end());
}

}  // namespace tinopt
