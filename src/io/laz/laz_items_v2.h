// Point-wise chunks (compressor 2, LAS point formats 0-5): items point10, gpstime11, rgb12 and byte, version 2.
//
// A chunk starts with its first record uncompressed; every later record is decoded item by item from one
// arithmetic stream, each item predicting from the previous record's values of the same item.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/laz/laz_arithmetic.h"
#include "io/laz/laz_integer.h"
#include "io/laz/laz_median.h"
#include "io/laz/laz_vlr.h"

namespace tinopt::laz {

class Point10Decoder {
 public:
  Point10Decoder();
  void init(const std::uint8_t* first);  // first record of the chunk (raw)
  void decode(ArithmeticDecoder& dec, std::uint8_t* out);

 private:
  SymbolModel& lazy_model(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::array<std::uint32_t, 256>& epoch,
                          std::uint8_t key);

  std::uint8_t last_[20] = {};
  std::uint16_t last_intensity_[16] = {};
  std::int32_t last_z_[8] = {};
  Median5 dx_median_[16], dy_median_[16];
  SymbolModel changed_;
  SymbolModel scan_angle_[2];
  IntegerDecompressor intensity_, source_, dx_, dy_, z_;
  // Models keyed by the previous value of the field, made on first use and reset lazily per chunk.
  std::array<std::unique_ptr<SymbolModel>, 256> flags_, class_, user_;
  std::array<std::uint32_t, 256> flags_epoch_{}, class_epoch_{}, user_epoch_{};
  std::uint32_t epoch_ = 0;  // chunk counter: a model whose epoch differs is stale
};

class GpsTime11Decoder {
 public:
  GpsTime11Decoder();
  void init(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* out);

 private:
  // Four interleaved time sequences (e.g. several scanners): each has its last time and typical step.
  std::uint64_t time_[4] = {};
  std::int32_t step_[4] = {};
  std::int32_t extreme_[4] = {};  // how often in a row the step was far off the typical one
  std::uint32_t last_ = 0, next_ = 0;
  SymbolModel multi_, zero_step_;
  IntegerDecompressor ic_;
};

class Rgb12Decoder {
 public:
  Rgb12Decoder();
  void init(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* out);

 private:
  std::uint16_t last_[3] = {};
  SymbolModel used_;
  std::vector<SymbolModel> diff_;  // low and high byte of each channel: r lo, r hi, g lo, g hi, b lo, b hi
};

class BytesDecoder {
 public:
  explicit BytesDecoder(std::size_t n);
  void init(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* out);

 private:
  std::vector<std::uint8_t> last_;
  std::vector<SymbolModel> models_;  // one per byte position
};

// Decodes the chunks of one item list; holds its models across chunks so that nothing is allocated per chunk.
class PointwiseChunkDecoder {
 public:
  explicit PointwiseChunkDecoder(const LazVlr& vlr);
  // Decodes `points` records of `record_length` bytes from the chunk's `bytes` bytes (at `file_offset`).
  void decode_chunk(const std::string& path, const std::uint8_t* chunk, std::size_t bytes, std::uint64_t file_offset,
                    std::uint64_t points, std::uint16_t record_length, std::uint8_t* out);

 private:
  struct Slot {
    std::uint16_t type;
    std::uint16_t offset;  // within the record
    std::uint16_t index;   // into the vector of its type
  };
  std::vector<Slot> slots_;
  std::vector<Point10Decoder> point10_;
  std::vector<GpsTime11Decoder> gps_;
  std::vector<Rgb12Decoder> rgb_;
  std::vector<BytesDecoder> bytes_;
  std::uint16_t record_length_ = 0;
  ArithmeticDecoder dec_;
};

}  // namespace tinopt::laz
