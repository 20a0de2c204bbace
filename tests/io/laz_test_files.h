// The shared LAZ samples taken apart (header, laszip VLR, chunk table) and put back together with other
// chunks and tables, for the LAZ tests and benchmarks. Reads the LAS header fields itself, not via the reader.
#pragma once
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_vlr.h"

namespace tinopt::laz::test {

using Bytes = std::vector<std::uint8_t>;

inline Bytes load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <class T>
T get(const Bytes& b, std::size_t at) {
  if (at + sizeof(T) > b.size()) throw std::runtime_error("read past the end of a test file");
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}
template <class T>
void set(Bytes& b, std::size_t at, T v) {
  if (at + sizeof(T) > b.size()) throw std::runtime_error("write past the end of a test file");
  std::memcpy(b.data() + at, &v, sizeof v);
}

// Where the records are in a LAS or LAZ file.
struct LasLayout {
  std::uint32_t point_data_offset = 0;
  std::uint16_t record_length = 0;
  std::uint64_t points = 0;
  std::uint64_t points_end = 0;  // first EVLR or end of file
};

inline LasLayout las_layout(const Bytes& f) {
  LasLayout l;
  l.point_data_offset = get<std::uint32_t>(f, 96);
  l.record_length = get<std::uint16_t>(f, 105);
  l.points = get<std::uint32_t>(f, 107);
  l.points_end = f.size();
  if (f.at(25) >= 4) {
    if (const auto count64 = get<std::uint64_t>(f, 247); count64 != 0) l.points = count64;
    if (get<std::uint32_t>(f, 243) != 0) l.points_end = get<std::uint64_t>(f, 235);
  }
  return l;
}

struct LazSample {
  std::string path;
  Bytes file;
  LasLayout layout;
  std::size_t vlr_payload = 0;  // file offset of the laszip VLR payload
  std::uint16_t vlr_bytes = 0;
  LazVlr vlr;
  std::uint64_t table_offset = 0;

  LazVlr parse_vlr(const Bytes& f) const {
    return parse_laz_vlr(path, f.data() + vlr_payload, vlr_bytes, vlr_payload, get<std::uint16_t>(f, 105));
  }
};

inline LazSample lazsample(const std::string& path, Bytes file) {
  LazSample s;
  s.path = path;
  s.file = std::move(file);
  s.layout = las_layout(s.file);
  std::size_t at = get<std::uint16_t>(s.file, 94);
  const std::uint32_t vlrs = get<std::uint32_t>(s.file, 100);
  for (std::uint32_t i = 0; i < vlrs; ++i) {
    const std::uint16_t n = get<std::uint16_t>(s.file, at + 20);
    if (get<std::uint16_t>(s.file, at + 18) == kLazVlrRecordId) {
      s.vlr_payload = at + 54;
      s.vlr_bytes = n;
    }
    at += 54 + n;
  }
  if (s.vlr_payload == 0) throw std::runtime_error(path + ": no laszip VLR");
  s.vlr = s.parse_vlr(s.file);
  s.table_offset = get<std::uint64_t>(s.file, s.layout.point_data_offset);
  return s;
}

// Random access to bytes in memory.
class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(const Bytes& b, std::string path = "mem") : b_(b), path_(std::move(path)) {}
  std::uint64_t size() const override { return b_.size(); }
  void read_at(std::uint64_t offset, void* buffer, std::size_t n, const std::string& what) const override {
    if (offset > b_.size() || n > b_.size() - offset)
      throw Error(path_ + ": truncated file: it ends at byte " + std::to_string(b_.size()) + " inside " + what);
    std::memcpy(buffer, b_.data() + offset, n);
  }

 private:
  const Bytes& b_;
  std::string path_;
};

// A LAS 1.0-1.2 sample rebuilt around other chunks: the header and VLRs are kept, the laszip VLR gets
// `chunk_size`, the header `point_count`; then the table pointer, the chunks and `table` (from
// encode_chunk_table). The result has no EVLRs.
inline Bytes rebuild(const LazSample& s, const std::vector<Bytes>& chunks, std::uint32_t chunk_size,
                     std::uint32_t point_count, const Bytes& table) {
  if (s.file.at(25) >= 4) throw std::runtime_error("rebuild() handles LAS 1.0-1.2 samples only");
  Bytes f(s.file.begin(), s.file.begin() + s.layout.point_data_offset);
  set<std::uint32_t>(f, s.vlr_payload + 12, chunk_size);
  set<std::uint32_t>(f, 107, point_count);
  f.resize(f.size() + 8);
  for (const Bytes& c : chunks) f.insert(f.end(), c.begin(), c.end());
  set<std::uint64_t>(f, s.layout.point_data_offset, f.size());
  f.insert(f.end(), table.begin(), table.end());
  return f;
}

// The single chunk of a one-chunk sample.
inline Bytes only_chunk(const LazSample& s) {
  return Bytes(s.file.begin() + s.layout.point_data_offset + 8, s.file.begin() + static_cast<std::ptrdiff_t>(s.table_offset));
}

}  // namespace tinopt::laz::test
